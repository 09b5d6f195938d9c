"""Segment lists with known answers, built by hand (the doodle parser is another module)."""

from __future__ import annotations

from kiosk.doodle.model import Segment

#: One doodle per motion, for a cat whose body centre stands at x = 650.
MOTIONS: dict[str, list[Segment]] = {
    "stand": [Segment("stand", 0.0, 1.0, 650.0, 650.0)],
    "walk": [Segment("walk", 0.0, 2.0, 650.0, 1250.0)],
    "trot": [Segment("trot", 0.0, 1.2, 650.0, 1200.0, footholds=(800.0, 950.0, 1100.0))],
    "gallop": [Segment("gallop", 0.0, 1.0, 650.0, 1650.0, footholds=(950.0, 1350.0))],
    "jump": [Segment("jump", 0.0, 1.0, 650.0, 1050.0, apex_height=200.0, apex_x=850.0)],
    "sit": [Segment("sit", 0.0, 1.5, 650.0, 650.0), Segment("stand", 1.5, 2.0, 650.0, 650.0)],
    "sequence": [
        Segment("stand", 0.0, 0.5, 650.0, 650.0),
        Segment("walk", 0.5, 2.0, 650.0, 1000.0),
        Segment("jump", 2.0, 2.9, 1000.0, 1300.0, apex_height=150.0, apex_x=1150.0),
        Segment("trot", 2.9, 3.9, 1300.0, 1000.0, direction=-1.0),
        Segment("sit", 3.9, 4.8, 1000.0, 1000.0),
    ],
}
