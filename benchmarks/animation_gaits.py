"""Gaits per species: stride frequency against dynamic similarity, duty factors, footfalls.

Generated drawings of a cat, a kitten, a dachshund and a horse (every style,
facing either way; ``tests/sketch/synthetic.py``) are recognised, their
species guessed (``kiosk.bodyplans``), and random visitor doodles
(``tests/doodle/synthetic.py``, stretched to each drawing's height and torso)
are interpreted and animated with the guessed body plan. For every walk, trot
and gallop segment the animation's own feet are measured:

- stride frequency: one over the median time between a foot's lift-offs (a
  segment too short for two lift-offs of one foot: lift-offs per foot over
  its duration), against Alexander & Jayes' ``f = Fr**0.2 sqrt(g/h) / 2.3``
  at the species' typical size and the doodle's mean speed;
- duty factor: the share of the stepping time each foot is planted;
- footfall order of the first cycle (near legs are L) and, for gallops, the
  type: rotary (the fore pair lands in the opposite order to the hind pair),
  transverse (the same order) or a three-beat canter;
- stance length (walk, trot): planted legs' shoulder- or hip-to-toe
  distance over the drawn one (side-on frames: not while turning round);
  gallop stride in hip heights, spine flexion (angle between the first and
  last spine bone, range over the segment's middle) and head bob (in
  standing heights);
- rows are by the gait drawn; a segment the body played in another gait (a
  walk its legs could take only in a scurry is trotted, ``plan_drawn``) is
  counted at the end of the row.

Then the same cat drawing and doodles played as ``--species cat``, ``horse``
and a 50/50 mix: strides per second of each, and the horse over the cat, over
the whole animation (a jump's take-off and a sit's shuffle count as strides, and
are the same for every species) and over the walk, trot and gallop segments only.
For the doodles where the horse strides more than 0.7 times as often as the
cat: which of its gait segments stepped more often than the body's timing
asked, and why (``kiosk.animation.gait.plan_gait``'s notes): landings for the
doodle's ground touches, or reach, a planted foot that would otherwise stand
further from its shoulder or hip than the gait allows (in a short segment, the
first or last stance: a walk's feet lift and land up to 3/4 of a cycle apart
while the body starts or stops).

Last, the same on the hand-drawn example files (``examples/``, made apart from
the generators): every example drawing with every gait doodle as a kitten, a
cat, a dachshund, a dog and a horse, and the horse over the cat doodle by
doodle.

Targets (issue 10): species right >= 90 %; frequency within a factor 1.6
of the prediction for >= 90 % of segments; horse <= 0.7 x cat with the mix in
between; horse gallops transverse, cat rotary. Issue 11: gallop stride >= 2
hip heights, spine flexion >= 15 degrees; planted legs >= 0.85 of their
length in >= 95 % of walk and trot stance frames.

Run: ``PYTHONPATH=$PWD python benchmarks/animation_gaits.py [--count N]``.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import statistics
import sys
from collections import defaultdict
from collections.abc import Iterator
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kiosk import bodyplans
from kiosk.animation import animate
from kiosk.animation.body import GAIT_NAMES, BodyPlan
from kiosk.animation.model import Animation
from kiosk.animation.plan import CONTROLLERS, GRAVITY, MotionPlan, SegmentContext
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX
from kiosk.doodle.interpret import interpret
from kiosk.doodle.model import Segment
from kiosk.errors import NotInterpretable
from kiosk.sketch.model import LEG_NAMES, Character
from kiosk.sketch.recognize import recognize
from kiosk.strokes import Stroke
from tests.doodle.synthetic import GROUND_Y, HEIGHT, TORSO, random_doodle
from tests.sketch.synthetic import styled_drawing

PRESETS = {"cat": "cat", "kitten": "cat", "dachshund": "dog", "horse": "horse"}
GAITS = ("walk", "trot", "gallop")
SHORT = {"fore_near": "LF", "fore_far": "RF", "rear_near": "LH", "rear_far": "RH"}


def drawing(rng: np.random.Generator, preset: str) -> Character | None:
    """A generated drawing of ``preset`` in a random style, recognised (None if it fails)."""
    made = styled_drawing(rng, preset, shuffle=True, reverse=True)
    try:
        return recognize(made.strokes)
    except (NotInterpretable, ValueError):
        return None


def fitted_doodle(seed: int, character: Character) -> list[Stroke]:
    """A random doodle drawn for the test cat, stretched to ``character``'s height and torso."""
    doodle = random_doodle(seed)
    sx = character.torso_length / TORSO
    sy = character.standing_height / HEIGHT
    x0 = float(character.joint("root")[0])
    out = []
    for stroke in doodle.strokes:
        points = np.asarray(stroke.points, dtype=float).copy()
        points[:, 0] = x0 + (points[:, 0] - 200.0) * sx
        points[:, 1] = character.ground_y + (points[:, 1] - GROUND_Y) * sy
        out.append(Stroke.from_points(points, stroke.times))
    return out


def liftoffs(contacts: np.ndarray, times: np.ndarray) -> list[np.ndarray]:
    """Per leg, the times a planted foot lifts."""
    return [times[1:][contacts[:-1, k] & ~contacts[1:, k]] for k in range(contacts.shape[1])]


def landings(contacts: np.ndarray, times: np.ndarray) -> list[tuple[float, int]]:
    """(time, leg) of every landing, in time order."""
    out = []
    for k in range(contacts.shape[1]):
        for t in times[1:][~contacts[:-1, k] & contacts[1:, k]]:
            out.append((float(t), k))
    return sorted(out)


def measure(
    animation: Animation, segment: Segment, index: int, character: Character, body: BodyPlan
) -> dict[str, object] | None:
    """The figures of one gait segment (see the module docstring)."""
    inside = [k for k, f in enumerate(animation.frames) if f.segment == index]
    frames = [animation.frames[k] for k in inside]
    if len(frames) < 10:
        return None
    times = np.array([f.t for f in frames])
    contacts = np.array([[f.contacts[leg] for leg in LEG_NAMES] for f in frames])
    nodes = np.array([np.vstack([f.joints, f.ends]) for f in frames])
    # A foot that lifts after the segment starts but before its first frame (a trot setting
    # off from a sit) lifts between the last frame before the segment and its first.
    before = animation.frames[max(inside[0] - 1, 0)]
    lifts = liftoffs(
        np.vstack([[before.contacts[leg] for leg in LEG_NAMES], contacts]),
        np.r_[before.t, times],
    )
    intervals = [np.diff(x) for x in lifts if len(x) >= 2]
    duration = float(segment.duration)
    if intervals:
        measured = 1.0 / float(np.median(np.concatenate(intervals)))
    else:
        counts = [len(x) for x in lifts]
        if max(counts) == 0:
            return None
        measured = float(np.mean(counts)) / duration
    mpp = body.standing_height_m / character.standing_height
    hip = float(character.ground_y - character.joint("rear_near_hip")[1])
    h = hip * mpp
    v = abs(segment.x_end - segment.x_start) * mpp / max(duration, 1e-6)
    froude = v * v / (GRAVITY * h)
    predicted = froude**0.2 * math.sqrt(GRAVITY / h) / 2.3
    # Duty factor over the stepping time (first lift-off to last landing).
    events = [t for x in lifts for t in x]
    lands = landings(contacts, times)
    duty = math.nan
    if events and lands:
        window = (times >= min(events)) & (times <= lands[-1][0])
        if window.sum() > 3:
            duty = float(contacts[window].mean())
    order = ""
    kind = ""
    if lands:
        first = [k for _, k in lands[:4]]
        order = " ".join(SHORT[LEG_NAMES[k]] for k in first)
        if segment.type == "gallop":
            kind = gallop_type(lands)
    out: dict[str, object] = {
        "type": segment.type,
        "measured": measured,
        "predicted": predicted,
        "duty": duty,
        "order": order,
        "gallop_type": kind,
        "suspension": bool((contacts.sum(axis=1) == 0).any()),
        "duration": duration,
        "froude": froude,
        "steps": [len(x) for x in lifts],
    }
    middle = slice(len(frames) // 4, max(len(frames) // 4 + 1, 3 * len(frames) // 4))
    if segment.type in ("walk", "trot"):
        ratios = []
        # While the animal turns round the side view foreshortens its legs: those frames
        # do not show how long a leg is.
        yaw = np.array([float(getattr(f, "yaw", 0.0) or 0.0) for f in frames])
        side_on = np.abs(np.cos(yaw)) > 0.999
        for k, (base, _, toe, _) in enumerate(LEG_CHAINS.values()):
            rest = float(np.hypot(*(character.joint(toe) - character.joint(base))))
            planted = contacts[:, k] & side_on
            length = np.hypot(
                *(nodes[planted, NODE_INDEX[toe]] - nodes[planted, NODE_INDEX[base]]).T
            )
            ratios.extend(length / max(rest, 1e-6))
        out["stance_ok"] = float(np.mean(np.array(ratios) >= 0.85)) if ratios else math.nan
    if segment.type == "gallop":
        out["stride_h"] = abs(segment.x_end - segment.x_start) / duration / measured / hip
        bones = []
        for a, b in (("root", "spine_1"), ("spine_2", "spine_3")):
            d = nodes[:, NODE_INDEX[b]] - nodes[:, NODE_INDEX[a]]
            bones.append(np.arctan2(d[:, 1], d[:, 0]))
        flex = np.degrees(np.unwrap(bones[1] - bones[0]))
        out["spine"] = float(np.ptp(flex[middle]))
        head = nodes[middle, NODE_INDEX["head"], 1] - nodes[middle, NODE_INDEX["spine_3"], 1] * 0
        out["head_bob"] = float(np.ptp(head)) / character.standing_height
    return out


def gallop_type(lands: list[tuple[float, int]]) -> str:
    """rotary, transverse or canter, from the first hind pair and the fore pair after it."""
    sides = {0: "L", 1: "R", 2: "L", 3: "R"}
    times = defaultdict(list)
    for t, k in lands:
        times[k].append(t)
    if any(len(times[k]) == 0 for k in range(4)):
        return "?"
    # One cycle: from the first hind landing, the next landing of each foot.
    start = min(times[2][0], times[3][0])
    nxt = {k: min((t for t in times[k] if t >= start - 1e-9), default=math.inf) for k in range(4)}
    if abs(nxt[0] - nxt[3]) < 1e-6 or abs(nxt[1] - nxt[2]) < 1e-6:
        return "canter"
    hind = sorted((2, 3), key=lambda k: nxt[k])
    fore = sorted((0, 1), key=lambda k: nxt[k])
    return "transverse" if sides[hind[0]] == sides[fore[0]] else "rotary"


def strides_per_second(animation: Animation, segments: list[Segment] | None = None) -> float:
    """Lift-offs per foot per second over the whole animation, or (``segments``) over its
    walk, trot and gallop segments only (a jump's take-off or a sit's shuffle is no stride;
    a foot lifting between a segment's last frame and a gait's first, as a trot sets off
    from a sit, lifts in the gait)."""
    frames = animation.frames
    if len(frames) < 2:
        return 0.0
    duration = animation.duration
    contacts = np.array([[f.contacts[leg] for leg in LEG_NAMES] for f in frames])
    lifted = contacts[:-1] & ~contacts[1:]
    if segments is not None:
        gaits = {i for i, s in enumerate(segments) if s.type in GAITS}
        lifted &= np.array([f.segment in gaits for f in frames[1:]])[:, None]
        duration = sum(float(segments[i].duration) for i in gaits)
    return float(lifted.sum()) / 4.0 / max(duration, 1e-6)


@contextlib.contextmanager
def plan_notes() -> Iterator[dict[int, dict[str, float]]]:
    """While open, each walk, trot and gallop plan's notes (why it took its count of
    cycles, :func:`kiosk.animation.gait.plan_gait`) by segment index."""
    notes: dict[int, dict[str, float]] = {}
    saved = {name: CONTROLLERS[name] for name in GAITS}

    def recording(name: str):  # type: ignore[no-untyped-def]
        def plan(context: SegmentContext) -> MotionPlan:
            made = saved[name](context)
            notes[context.index] = dict(made.notes)
            return made

        return plan

    CONTROLLERS.update({name: recording(name) for name in GAITS})
    try:
        yield notes
    finally:
        CONTROLLERS.update(saved)


def stepped_more(notes: dict[str, float], lifted: float) -> str:
    """Why a gait segment of ``lifted`` lift-offs per foot stepped more than its timing asked:
    ``"touches"`` (landings for the doodle's ground touches), ``"reach"`` (a planted foot
    would have reached beyond the gait's reach), both, or ``""``."""
    timed, touches = notes.get("timed_cycles", math.nan), notes.get("touch_cycles", math.nan)
    why = []
    if touches > timed + 1e-9:
        why.append("touches")
    if lifted > touches + 1e-9 and notes.get("touch_reach", 0.0) > notes.get("reach_limit", 1.0):
        why.append("reach")
    return "+".join(why)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=12, help="drawings per preset")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--outliers", action="store_true", help="list segments off by > 1.6")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    rows: dict[tuple[str, str], list[dict[str, object]]] = defaultdict(list)
    right = total = 0
    for preset, species in PRESETS.items():
        for n in range(args.count):
            character = drawing(rng, preset)
            if character is None:
                continue
            guess = bodyplans.guess(character)
            total += 1
            right += guess.species == species
            body = bodyplans.choose(character, like=guess)
            seed = 1000 * n + 17 * len(preset)
            try:
                segments = interpret(fitted_doodle(seed, character), character)
            except NotInterpretable:
                continue
            with plan_notes() as notes:
                animation = animate(character, segments, fps=60.0, body=body)
            for index, segment in enumerate(segments):
                if segment.type in GAITS:
                    figures = measure(animation, segment, index, character, body)
                    if figures is not None:
                        figures["played"] = GAIT_NAMES[int(notes[index]["gait"])]
                        rows[(preset, segment.type)].append(figures)
    print(f"species right: {right}/{total} = {100.0 * right / max(total, 1):.1f} %  (target >= 90)")
    print()
    header = (
        f"{'drawing':<10} {'gait':<7} {'n':>3} {'f meas':>7} {'f pred':>7} {'ratio':>6} "
        f"{'in 1.6':>6} {'duty':>5} {'order (first)':<14} {'type':<18} extra"
    )
    print(header)
    print("-" * len(header))
    within = count = 0
    for (preset, gait), items in sorted(
        rows.items(), key=lambda kv: (kv[0][0], GAITS.index(kv[0][1]))
    ):
        measured = [float(i["measured"]) for i in items]  # type: ignore[arg-type]
        predicted = [float(i["predicted"]) for i in items]  # type: ignore[arg-type]
        ratios = [m / p for m, p in zip(measured, predicted, strict=True)]
        ok = sum(1 / 1.6 <= r <= 1.6 for r in ratios)
        if args.outliers:
            for i, r in zip(items, ratios, strict=True):
                if not 1 / 1.6 <= r <= 1.6:
                    print(
                        f"  outlier {preset} {gait}: {float(i['duration']):.2f} s, "
                        f"Fr {float(i['froude']):.3f}, lift-offs {i['steps']}, "  # type: ignore[arg-type]
                        f"f {float(i['measured']):.2f} vs {float(i['predicted']):.2f}"  # type: ignore[arg-type]
                    )
        within += ok
        count += len(ratios)
        duty = statistics.median(
            float(i["duty"]) for i in items if not math.isnan(float(i["duty"]))
        )  # type: ignore[arg-type]
        orders = defaultdict(int)
        types = defaultdict(int)
        for i in items:
            orders[str(i["order"])] += 1
            if i["gallop_type"]:
                types[str(i["gallop_type"])] += 1
        order = max(orders, key=lambda o: orders[o])
        kind = ", ".join(f"{k} {v}" for k, v in sorted(types.items()))
        # Segments played in another gait (a scurrying walk trotted, a flicked one galloped).
        played = defaultdict(int)
        for i in items:
            if i["played"] not in (gait, "canter"):
                played[str(i["played"])] += 1
        other = "".join(f" (played as {k}: {v})" for k, v in sorted(played.items()))
        extra = ""
        if gait in ("walk", "trot"):
            stance = [float(i["stance_ok"]) for i in items]  # type: ignore[arg-type]
            extra = f"stance>=0.85 {100 * statistics.mean(stance):.0f}%{other}"
        else:
            stride = min(float(i["stride_h"]) for i in items)  # type: ignore[arg-type]
            spine = min(float(i["spine"]) for i in items)  # type: ignore[arg-type]
            bob = max(float(i["head_bob"]) for i in items)  # type: ignore[arg-type]
            susp = sum(bool(i["suspension"]) for i in items)
            extra = (
                f"stride>={stride:.2f}h spine>={spine:.0f}deg head bob<={bob:.2f}H "
                f"suspension {susp}/{len(items)}"
            )
        print(
            f"{preset:<10} {gait:<7} {len(items):>3} {statistics.median(measured):>7.2f} "
            f"{statistics.median(predicted):>7.2f} {statistics.median(ratios):>6.2f} "
            f"{ok:>3}/{len(items):<2} {duty:>5.2f} {order:<14} {kind:<18} {extra}"
        )
    print()
    print(
        f"segments within a factor 1.6 of the prediction: {within}/{count} = "
        f"{100.0 * within / max(count, 1):.1f} %  (target >= 90)"
    )

    # The same drawing and doodles as a cat, a horse and a 50/50 mix.
    cat_drawing = None
    while cat_drawing is None:
        cat_drawing = drawing(rng, "cat")
    plans = {
        "cat": bodyplans.body_for("cat"),
        "horse": bodyplans.body_for("horse"),
        "mix": bodyplans.choose(mix="cat:0.5,horse:0.5"),
    }
    rates: dict[str, list[float]] = defaultdict(list)
    gait_rates: dict[str, list[float]] = defaultdict(list)
    kinds: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
    horse_notes: list[tuple[list[Segment], Animation, dict[int, dict[str, float]]]] = []
    for seed in range(args.count * 2):
        try:
            segments = interpret(fitted_doodle(seed, cat_drawing), cat_drawing)
        except NotInterpretable:
            continue
        if not any(s.type in GAITS for s in segments):
            continue
        for name, body in plans.items():
            with plan_notes() as notes:
                animation = animate(cat_drawing, segments, fps=60.0, body=body)
            if name == "horse":
                horse_notes.append((segments, animation, notes))
            rates[name].append(strides_per_second(animation))
            gait_rates[name].append(strides_per_second(animation, segments))
            for index, segment in enumerate(segments):
                if segment.type == "gallop":
                    figures = measure(animation, segment, index, cat_drawing, body)
                    if figures is not None:
                        kinds[name][str(figures["gallop_type"])] += 1
    print()
    print(f"same drawing and doodle ({len(rates['cat'])} doodles), strides per second:")
    for name in plans:
        gallops = ", ".join(f"{k} {v}" for k, v in sorted(kinds[name].items()))
        print(
            f"  {name:<6} median {statistics.median(rates[name]):.2f} (gait segments "
            f"{statistics.median(gait_rates[name]):.2f})  gallops: {gallops}"
        )
    for label, table in (("whole animation", rates), ("gait segments", gait_rates)):
        ratio = [h / c for h, c in zip(table["horse"], table["cat"], strict=True) if c > 0]
        between = sum(
            min(c, h) - 1e-9 <= m <= max(c, h) + 1e-9
            for c, h, m in zip(table["cat"], table["horse"], table["mix"], strict=True)
        )
        under = sum(r <= 0.7 for r in ratio)
        print(
            f"  horse / cat over the {label}: median {statistics.median(ratio):.2f}, worst "
            f"{max(ratio):.2f}, <= 0.7 in {under}/{len(ratio)} (target <= 0.7); mix in "
            f"between: {between}/{len(ratio)}"
        )
    # Why the horse steps more often than its own timing asks, doodle by doodle.
    ratio = [h / c for h, c in zip(gait_rates["horse"], gait_rates["cat"], strict=True)]
    misses = [i for i, r in enumerate(ratio) if r > 0.7]
    reasons: dict[str, int] = defaultdict(int)
    reach_excess = []
    for i in misses:
        segments, animation, notes = horse_notes[i]
        for index, note in notes.items():
            frames = [f for f in animation.frames if f.segment == index]
            contacts = np.array([[f.contacts[leg] for leg in LEG_NAMES] for f in frames])
            lifted = float((contacts[:-1] & ~contacts[1:]).sum()) / 4.0
            why = stepped_more(note, lifted)
            if why:
                reasons[why] += 1
            if "reach" in why:
                reach_excess.append(note["touch_reach"] / note["reach_limit"])
    told = ", ".join(f"{why} {n}" for why, n in sorted(reasons.items())) or "none"
    print(
        f"  the {len(misses)} doodles over 0.7: horse gait segments that stepped more than "
        f"its timing asked, and why: {told}"
    )
    if reach_excess:
        print(
            "    at the timed count a planted foot would reach "
            f"{min(reach_excess):.2f}-{max(reach_excess):.2f} x the gait's reach"
        )
    example_files()


#: The hand-drawn example files (not the generators): drawings and doodles.
EXAMPLE_DRAWINGS = ("cat", "cat_left", "cat_with_ears")
EXAMPLE_DOODLES = ("walk", "trot", "gallop", "doodle_sequence", "doodle_right_to_left")
EXAMPLE_BODIES = ("kitten", "cat", "dachshund", "dog", "horse")


def example_files() -> None:
    """The same figures on the hand-drawn example files: every example drawing with every
    gait doodle, as each body plan (frequency against the prediction), and the horse over
    the cat with the 50/50 mix between them, doodle by doodle."""
    from kiosk.files.drawing import read_drawing

    examples = Path(__file__).resolve().parents[1] / "examples"
    bodies = {plan: bodyplans.body_for(plan) for plan in EXAMPLE_BODIES}
    bodies["mix"] = bodyplans.choose(mix="cat:0.5,horse:0.5")
    within = count = 0
    lines = []
    for name in EXAMPLE_DRAWINGS:
        character = recognize(read_drawing(examples / f"{name}.inkml"))
        for doodle in EXAMPLE_DOODLES:
            segments = interpret(read_drawing(examples / f"{doodle}.inkml"), character)
            played = {
                plan: animate(character, segments, fps=60.0, body=body)
                for plan, body in bodies.items()
            }
            ok = seen = 0
            for plan in EXAMPLE_BODIES:
                for index, segment in enumerate(segments):
                    figures = measure(played[plan], segment, index, character, bodies[plan])
                    if segment.type in GAITS and figures is not None:
                        ratio = float(figures["measured"]) / float(figures["predicted"])  # type: ignore[arg-type]
                        ok += 1 / 1.6 <= ratio <= 1.6
                        seen += 1
            within += ok
            count += seen
            rate = {
                plan: strides_per_second(played[plan], segments) for plan in ("cat", "horse", "mix")
            }
            low, high = sorted((rate["cat"], rate["horse"]))
            lines.append(
                f"  {name:<14} {doodle:<21} in 1.6 {ok:>2}/{seen:<2}  horse / cat "
                f"{rate['horse'] / max(rate['cat'], 1e-9):.2f}  mix between: "
                f"{'yes' if low - 1e-9 <= rate['mix'] <= high + 1e-9 else 'NO'}"
            )
    print()
    print(
        f"hand-drawn example files ({len(EXAMPLE_DRAWINGS)} drawings x "
        f"{len(EXAMPLE_DOODLES)} doodles, as {', '.join(EXAMPLE_BODIES)}):"
    )
    print("\n".join(lines))
    print(
        f"  segments within a factor 1.6 of the prediction: {within}/{count} = "
        f"{100.0 * within / max(count, 1):.1f} %"
    )


if __name__ == "__main__":
    main()
