"""Motion quality (issue 11) per motion and body plan, on generated drawings and doodles.

For every body (``tests/animation/quality.py``: kitten, cat, dachshund,
horse, long front legs, long legs, facing left, walking pose) and every
doodle (walk, trot, gallop, jump, sit, a walk out and back, a sequence), read
by the real interpreter and played at 60 fps at the animal's scale:

- ``turn``: the largest turn of any bone between two frames, degrees (target <= 30);
- ``step``: the largest move of any joint relative to the root, in H (<= 0.35);
- sit: pelvis over its standing height (<= 0.35), hocks above the ground in
  H (<= 0.15), torso pitch in degrees (30-70, or for a long body on short legs at least 0.8
  of the steepest its straight forelegs allow), forefeet planted, seated to the end;
- jump: gravity of each flight of the root, m/s^2 (5-20); each landing: the frames the body
  goes on down after the forefeet touch (3-6), the largest loss of its fall speed in one frame
  over the touch-down speed (<= 0.6; 1 is a dead stop) and the largest bone turn about the
  touch-down;
- gallop: stride in hip heights (>= 2) and spine flexion in degrees (>= 15);
- walk, trot: share of stance frames whose planted legs keep 0.85 of their drawn length
  (>= 0.95);
- turn round: seconds it takes (>= 0.25), and the torso's drawn width over its depth when it
  faces the viewer half-way (a card seen edge-on: 0).

Run: ``PYTHONPATH=$PWD .venv/bin/python benchmarks/animation_quality.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.animation.quality import (
    BODIES,
    MOTIONS,
    body,
    end_on_width,
    flight_gravity,
    gallop_measures,
    landing_measures,
    metres_per_pixel,
    played,
    sit_measures,
    sit_torso_range,
    smoothness,
    stance_share,
    turn_measures,
)


def main() -> None:
    started = time.perf_counter()
    failures = 0
    print(f"{'body':12} {'motion':9} {'segments':34} {'turn':>6} {'step':>5}  details")
    for name in BODIES:
        character = body(name)
        for motion in MOTIONS:
            animation, segments = played(motion, name)
            turn, step = smoothness(animation, character)
            bad = turn > 30.0 or step > 0.35
            details = []
            if any(s.type == "sit" for s in segments):
                sit = sit_measures(animation, character, segments)
                low, high = sit_torso_range(character)
                ok = (
                    sit.pelvis <= 0.35
                    and sit.hocks <= 0.15
                    and low <= sit.torso <= high
                    and sit.forefeet_planted
                    and sit.seated_to_end
                )
                bad |= not ok
                details.append(
                    f"sit pelvis {sit.pelvis:.2f} hocks {sit.hocks:.2f} torso {sit.torso:.0f}"
                    f"{'' if sit.forefeet_planted else ' fore-lifted'}"
                    f"{'' if sit.seated_to_end else ' not-held'}"
                )
            if any(s.type == "jump" for s in segments):
                gravity = flight_gravity(animation, segments, metres_per_pixel(name))
                jumps = sum(s.type == "jump" for s in segments)
                bad |= len(gravity) < jumps or any(not 5.0 <= g <= 20.0 for g in gravity)
                details.append("g " + " ".join(f"{g:.1f}" for g in gravity))
                for landing in landing_measures(animation, character, segments):
                    bad |= not 3 <= landing.falling <= 7 or landing.sharpest > 0.6
                    details.append(
                        f"land {landing.falling} fr, stop {landing.sharpest:.2f}, "
                        f"turn {landing.turn:.0f}"
                    )
            if motion == "gallop":
                stride, spine = gallop_measures(animation, character, segments)
                bad |= not (stride >= 2.0 and spine >= 15.0)
                details.append(f"stride {stride:.2f} h, spine {spine:.0f} deg")
            if motion in ("walk", "trot"):
                share = stance_share(animation, character)
                bad |= not share >= 0.95
                details.append(f"stance >= 0.85 in {100 * share:.0f} %")
            if motion in ("turn", "sequence"):
                seconds, yaw_step = turn_measures(animation)
                bad |= seconds < 0.25
                width = end_on_width(animation, character)
                wide = "" if width is None else f", end-on width {width:.2f} of depth"
                details.append(f"turn {seconds:.2f}s ({yaw_step:.0f} deg/frame{wide})")
            failures += bad
            types = " ".join(s.type for s in segments)
            print(
                f"{name:12} {motion:9} {types[:34]:34} {turn:6.1f} {step:5.2f}  "
                f"{'; '.join(details)}{'  <-- FAIL' if bad else ''}"
            )
    print(f"\n{failures} failing of {len(BODIES) * len(MOTIONS)}")
    print(f"({time.perf_counter() - started:.1f} s)")


if __name__ == "__main__":
    main()
