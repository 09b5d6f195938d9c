"""How long computing an animation takes, as a share of the time it plays.

Target: a 5 s doodle at 60 fps computed in at most 5% of its 5 s. The doodle
is hand-made segments for the test cat (walk, trot, jump, gallop, sit) and,
when the interpreter is there, a synthetic visitor doodle read by it. Then
every body plan on the example files (``examples/cat.inkml`` along the walk,
trot, gallop and sequence doodles), against the cat in the same run: a
horse's or a dog's walk tries more step counts and body paths before its
legs keep their reach (:func:`kiosk.animation.gait.plan_gait`), so it costs
more than the cat's.
Run: ``.venv/bin/python benchmarks/animation_speed.py``.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kiosk import bodyplans
from kiosk.animation import animate
from kiosk.animation.body import BodyPlan
from kiosk.doodle.model import Segment
from kiosk.sketch.model import Character
from tests.characters import make_cat

REPO = Path(__file__).resolve().parents[1]
#: The example doodles timed for every body plan, and the bodies.
EXAMPLE_DOODLES = ("walk", "trot", "gallop", "doodle_sequence")
EXAMPLE_BODIES = ("cat", "kitten", "dachshund", "dog", "horse")

FIVE_SECONDS = [
    Segment("walk", 0.0, 1.4, 650.0, 1000.0),
    Segment("trot", 1.4, 2.4, 1000.0, 1400.0, footholds=(1150.0, 1300.0)),
    Segment("jump", 2.4, 3.3, 1400.0, 1750.0, apex_height=250.0, apex_x=1580.0),
    Segment("gallop", 3.3, 4.2, 1750.0, 2600.0, footholds=(2100.0, 2450.0)),
    Segment("sit", 4.2, 5.0, 2600.0, 2600.0),
]


def measure(name: str, segments: list[Segment], repeats: int = 15) -> None:
    cat = make_cat()
    duration = sum(s.duration for s in segments)
    animate(cat, segments)  # warm up imports and caches
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        animation = animate(cat, segments, fps=60.0)
        times.append(time.perf_counter() - start)
    best, median = min(times), statistics.median(times)
    print(
        f"{name}: {len(animation.frames)} frames, {duration:.2f} s of animation; "
        f"computed in {median * 1e3:.1f} ms median ({best * 1e3:.1f} ms best) = "
        f"{100 * median / duration:.2f}% of its duration (target <= 5%), "
        f"{1e6 * median / len(animation.frames):.0f} us per frame"
    )


def share(character: Character, segments: list[Segment], body: BodyPlan, repeats: int = 7) -> float:
    """Median computing time of the animation over its duration."""
    animate(character, segments, fps=60.0, body=body)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        animate(character, segments, fps=60.0, body=body)
        times.append(time.perf_counter() - start)
    return statistics.median(times) / max(sum(s.duration for s in segments), 1e-6)


def example_files() -> None:
    """Every body plan on the example drawing and doodles: share of the duration, and the
    ratio to the cat's on the same doodle."""
    from kiosk.doodle.interpret import interpret
    from kiosk.files.drawing import read_drawing
    from kiosk.sketch.recognize import recognize

    character = recognize(read_drawing(REPO / "examples" / "cat.inkml"))
    print()
    print("examples/cat.inkml, computing time over duration (x the cat's on the same doodle):")
    print(f"{'doodle':<16}" + "".join(f"{name:>18}" for name in EXAMPLE_BODIES))
    worst = 0.0
    for doodle in EXAMPLE_DOODLES:
        segments = interpret(read_drawing(REPO / "examples" / f"{doodle}.inkml"), character)
        shares = {n: share(character, segments, bodyplans.body_for(n)) for n in EXAMPLE_BODIES}
        worst = max(worst, *shares.values())
        cells = "".join(
            f"{100 * shares[n]:>9.2f}% ({shares[n] / shares['cat']:.2f}x)" for n in EXAMPLE_BODIES
        )
        print(f"{doodle:<16}{cells}")
    print(f"worst: {100 * worst:.2f}% of the duration (target <= 5%)")


def main() -> None:
    measure("hand-made 5 s doodle", FIVE_SECONDS)
    try:
        from kiosk.doodle.interpret import interpret
        from tests.doodle.synthetic import DoodleBuilder
    except ImportError:
        return
    doodle = (
        DoodleBuilder(x=650.0, height=0.3 * 295.0)
        .walk(steps=3)
        .jump(length=350, apex=1.3)
        .trot(steps=3, stride=180)
        .sit()
        .build()
    )
    segments = interpret(doodle.strokes, make_cat())
    measure(f"interpreted visitor doodle {[s.type for s in segments]}", segments)
    example_files()


if __name__ == "__main__":
    main()
