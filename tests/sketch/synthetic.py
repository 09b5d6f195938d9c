"""Synthetic quadruped drawings with known parts and joints, for testing the recogniser.

:func:`make_drawing` builds a skeleton from :class:`Proportions` bottom-up
(feet on the ground line first, so legs of different lengths tilt the body as
in a real drawing), draws each of the twelve links along its bone in one of
the styles people use (a line, a closed ellipse, a scribble, a back-and-forth
fill), optionally adds annotations (ears, whiskers, stripes, an eye) at any
moment of the drawing, shuffles the stroke order, reverses strokes, tilts,
scales, moves and mirrors the whole. It returns the strokes and the true
labels and joints, defined the way the contract defines them:

- ``root`` and ``spine_3``: where the rear and fore upper-leg axes cross the
  torso axis; ``hip``/``shoulder``: the top end of the upper-leg link (or the
  crossing when the link starts above the axis);
- ``neck``: the end of the neck link at the torso; ``head``: where neck and
  head links meet; ``tail_1``: the end of the tail link at the torso; the
  tail bone split in quarters; knee/elbow, hock/wrist and toe where leg links
  meet.

Everything is driven by a seeded ``numpy.random.Generator``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from kiosk.sketch.model import END_NAMES, JOINT_NAMES, PART_NAMES
from kiosk.strokes import Stroke

__all__ = [
    "PRESETS",
    "STYLES",
    "Proportions",
    "SyntheticDrawing",
    "make_drawing",
    "random_proportions",
    "styled_drawing",
]

STYLES: tuple[str, ...] = ("line", "ellipse", "scribble", "fill")


@dataclass(frozen=True)
class Proportions:
    """Lengths in units of the torso bone (root to spine_3 = 1); angles in degrees."""

    torso_thickness: float = 0.32  # half-width of an ellipse torso
    overhang_rear: float = 0.15  # torso link behind the hip
    overhang_front: float = 0.15
    fore: tuple[float, float, float, float] = (0.33, 0.3, 0.15, 0.12)  # upper lower heel toes
    rear: tuple[float, float, float, float] = (0.33, 0.3, 0.15, 0.12)
    neck_length: float = 0.25
    neck_angle: float = 50.0  # above the horizontal, toward the front
    head_length: float = 0.3
    head_angle: float = -10.0  # below the horizontal (down toward the nose)
    head_thickness: float = 0.45  # width over length of the head ellipse
    tail_length: float = 0.5
    tail_angle: float = 35.0  # above the horizontal, toward the back; 90 is straight up
    lean: float = 0.0  # walking stance: forelegs reach forward, hind legs back (degrees)


PRESETS: dict[str, Proportions] = {
    "cat": Proportions(),
    "kitten": Proportions(
        torso_thickness=0.38,
        fore=(0.25, 0.22, 0.12, 0.12),
        rear=(0.25, 0.22, 0.12, 0.12),
        neck_length=0.18,
        head_length=0.45,
        head_thickness=0.75,
        tail_length=0.4,
    ),
    "horse": Proportions(
        torso_thickness=0.25,
        fore=(0.4, 0.42, 0.28, 0.08),
        rear=(0.42, 0.42, 0.3, 0.08),
        neck_length=0.5,
        neck_angle=60.0,
        head_length=0.4,
        head_angle=-40.0,
        head_thickness=0.35,
        tail_length=0.45,
        tail_angle=-30.0,
    ),
    "dachshund": Proportions(
        torso_thickness=0.16,
        overhang_rear=0.08,
        overhang_front=0.08,
        fore=(0.1, 0.09, 0.05, 0.06),
        rear=(0.1, 0.09, 0.05, 0.06),
        neck_length=0.15,
        neck_angle=40.0,
        head_length=0.25,
        tail_length=0.3,
        tail_angle=20.0,
    ),
    "long_legged": Proportions(
        torso_thickness=0.2,
        fore=(0.55, 0.55, 0.25, 0.1),
        rear=(0.55, 0.55, 0.25, 0.1),
        neck_length=0.35,
        neck_angle=65.0,
    ),
    "long_front": Proportions(
        fore=(0.45, 0.45, 0.2, 0.12),
        rear=(0.22, 0.2, 0.1, 0.1),
    ),
}


@dataclass(eq=False)
class SyntheticDrawing:
    """A generated drawing and its true reading."""

    strokes: list[Stroke]
    parts: dict[str, int]
    annotations: dict[int, str]
    facing: str
    joints: np.ndarray  # (26, 2) float, JOINT_NAMES order
    ends: np.ndarray  # (6, 2) float, END_NAMES order
    torso_length: float
    description: dict[str, object] = field(default_factory=dict)


def _unit(angle_degrees: float) -> np.ndarray:
    """Unit vector at ``angle_degrees`` counter-clockwise from +x, in y-down pixels."""
    a = np.radians(angle_degrees)
    return np.array([np.cos(a), -np.sin(a)])


def _leg(
    toe_x: float, lengths: tuple[float, ...], fore: bool, lean: float, rng: np.random.Generator
) -> dict[str, np.ndarray]:
    """Joints of one leg built upward from its toes on the ground line (y = 0)."""
    upper, lower, heel, toes = lengths
    toes_end = np.array([toe_x + toes, 0.0])
    toe = toes_end + toes * _unit(180.0 - rng.uniform(5, 20))
    # Directions from each joint up to the next, as angles from the vertical.
    if fore:
        angles = (rng.uniform(-12, 4), rng.uniform(-6, 6), rng.uniform(-8, 8))
        lean_sign = -1.0
    else:
        angles = (rng.uniform(-32, -15), rng.uniform(15, 32), rng.uniform(-20, -5))
        lean_sign = 1.0
    heel_angle, lower_angle, upper_angle = (a + lean_sign * lean for a in angles)

    def up(angle: float) -> np.ndarray:
        return _unit(90.0 - angle)

    wrist = toe + heel * up(heel_angle)
    elbow = wrist + lower * up(lower_angle)
    shoulder = elbow + upper * up(upper_angle)
    return {"top": shoulder, "elbow": elbow, "wrist": wrist, "toe": toe, "toes_end": toes_end}


def _line(a: np.ndarray, b: np.ndarray, rng: np.random.Generator, bow: float = 0.0) -> np.ndarray:
    length = float(np.linalg.norm(b - a))
    count = max(8, int(length / 2.5))
    t = np.linspace(0.0, 1.0, count)
    direction = (b - a) / max(length, 1e-9)
    normal = np.array([-direction[1], direction[0]])
    points = a + np.outer(t, b - a) + np.outer(bow * length * 4 * t * (1 - t), normal)
    return points + rng.normal(0.0, 0.004 * length + 0.2, points.shape)


def _link_points(
    a: np.ndarray,
    b: np.ndarray,
    style: str,
    width: float,
    rng: np.random.Generator,
    sloppy: float = 0.0,
) -> np.ndarray:
    """Points of a stroke drawn along the link from ``a`` to ``b`` in ``style``.

    ``width`` is the half-width of ellipses, scribbles and fills, in pixels;
    every style reaches exactly from ``a`` to ``b`` along the link.
    """
    length = float(np.linalg.norm(b - a))
    direction = (b - a) / max(length, 1e-9)
    normal = np.array([-direction[1], direction[0]])
    centre = (a + b) / 2
    if style == "line":
        return _line(a, b, rng, bow=rng.uniform(-0.03, 0.03) * (1 + sloppy))
    if style == "ellipse":
        count = max(40, int(np.pi * (length + 2 * width) / 3))
        start = rng.uniform(0, 2 * np.pi)
        turns = rng.uniform(1.0 - 0.08 * sloppy, 1.08 + 0.05 * sloppy)
        angle = start + np.linspace(0, 2 * np.pi * turns, count)
        points = (
            centre
            + np.outer(np.cos(angle) * length / 2, direction)
            + np.outer(np.sin(angle) * width, normal)
        )
    elif style == "scribble":
        cycles = max(4.0, rng.uniform(1.5, 3.0) * length / max(width, 1e-9))
        count = max(60, int(cycles * 30))
        t = np.linspace(0.0, 1.0, count)
        lateral = np.sin(2 * np.pi * cycles * t) * width
        points = a + np.outer(t, b - a) + np.outer(lateral, normal)
    else:  # fill: back-and-forth lines along the link
        spacing = 0.05 * length + 4.0
        rows = int(np.clip(2 * width / spacing * rng.uniform(0.8, 1.2), 3, 25))
        pieces = []
        for row in range(rows):
            offset = (row / (rows - 1) * 2 - 1) * width
            ends = (a, b) if row % 2 == 0 else (b, a)
            count = max(10, int(length / 4))
            t = np.linspace(0.0, 1.0, count)[:, None]
            pieces.append(ends[0] + t * (ends[1] - ends[0]) + offset * normal)
        points = np.concatenate(pieces)
    return points + rng.normal(0.0, 0.003 * length * (1 + sloppy) + 0.2, points.shape)


def _annotation_points(
    kind: str, joints: dict[str, np.ndarray], unit: float, rng: np.random.Generator
) -> tuple[np.ndarray, str]:
    """An annotation stroke (in the canonical frame) and the part it belongs to."""
    head, head_end = joints["head"], joints["head_end"]
    head_axis = (head_end - head) / np.linalg.norm(head_end - head)
    head_centre = (head + head_end) / 2
    if kind == "ear":
        # A small triangle standing on top of the head.
        base = head_centre + rng.uniform(-0.2, 0.15) * (head_end - head)
        up = np.array([head_axis[1], -head_axis[0]])
        up = up if up[1] < 0 else -up
        base = base + up * joints["head_width"][0]
        size = 0.12 * float(np.linalg.norm(head_end - head))
        points = np.array(
            [
                base - np.array([size, 0]),
                base + np.array([-0.3 * size, -1.6 * size]),
                base + np.array([size, 0]),
            ],
            dtype=float,
        )
        return _polyline(points, rng), "head"
    if kind == "whisker":
        start = head_end - 0.15 * (head_end - head)
        angle = rng.uniform(-25, 25)
        direction = _unit(angle) * np.sign(head_axis[0] or 1.0)
        reach = 0.5 * float(np.linalg.norm(head_end - head))
        return _line(start, start + reach * direction, rng), "head"
    if kind == "eye":
        where = head_centre + 0.2 * (head_end - head)
        return where + rng.normal(0, 0.2, (3, 2)), "head"
    # stripe: a short line across the body, inside the torso
    root, front = joints["root"], joints["spine_3"]
    where = root + rng.uniform(0.2, 0.8) * (front - root)
    half = 0.5 * joints["torso_width"][0]
    top = where + np.array([0.0, -half])
    bottom = where + np.array([rng.uniform(-0.05, 0.05) * unit, half])
    return _line(top, bottom, rng), "torso"


def _polyline(corners: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    pieces = [_line(corners[i], corners[i + 1], rng) for i in range(len(corners) - 1)]
    return np.concatenate(pieces)


def random_proportions(rng: np.random.Generator, preset: str = "cat") -> Proportions:
    """``preset`` with every proportion varied by up to about 15%."""
    base = PRESETS[preset]

    def vary(value: float, spread: float = 0.15) -> float:
        return float(value * rng.uniform(1 - spread, 1 + spread))

    return replace(
        base,
        torso_thickness=vary(base.torso_thickness),
        overhang_rear=vary(base.overhang_rear),
        overhang_front=vary(base.overhang_front),
        fore=tuple(vary(v) for v in base.fore),  # type: ignore[arg-type]
        rear=tuple(vary(v) for v in base.rear),  # type: ignore[arg-type]
        neck_length=vary(base.neck_length),
        neck_angle=base.neck_angle + rng.uniform(-10, 10),
        head_length=vary(base.head_length),
        head_angle=base.head_angle + rng.uniform(-10, 10),
        tail_length=vary(base.tail_length),
        tail_angle=base.tail_angle + rng.uniform(-10, 10),
    )


def styled_drawing(
    rng: np.random.Generator,
    preset: str,
    case: int | None = None,
    *,
    shuffle: bool = False,
    reverse: bool = False,
    marks: tuple[str, ...] = ("ear", "whisker"),
    scales: tuple[float, float] = (0.6, 1.6),
    sloppy: tuple[float, float] | None = None,
) -> SyntheticDrawing:
    """A drawing of ``preset``, its proportions varied, in one of four cases (``None``: at
    random): 0 with ``marks`` (annotations), 1 facing left, 2 the tail up, 3 the legs in a
    walking pose; every part drawn as a line, an ellipse, a scribble or a fill, at a scale
    drawn from ``scales``, as carelessly as drawn from ``sloppy`` (``None``: carefully).
    ``shuffle`` and ``reverse`` draw the strokes in any order and direction."""
    proportions = random_proportions(rng, preset)
    if case is None:
        case = int(rng.integers(0, 4))
    if case == 2:
        proportions = replace(proportions, tail_angle=float(rng.uniform(75, 105)))
    if case == 3:
        proportions = replace(proportions, lean=float(rng.uniform(10, 22)))
    scale = float(rng.uniform(*scales))
    care = float(rng.uniform(*sloppy)) if sloppy is not None else 0.0
    return make_drawing(
        rng,
        proportions,
        styles=STYLES,
        torso_style=None,
        head_style=None,
        shuffle=shuffle,
        reverse=reverse,
        facing="left" if case == 1 else "right",
        annotations=marks if case == 0 else (),
        scale=scale,
        sloppy=care,
    )


def make_drawing(
    rng: np.random.Generator,
    proportions: Proportions | None = None,
    *,
    styles: tuple[str, ...] = ("line",),
    torso_style: str | None = "ellipse",
    head_style: str | None = "ellipse",
    torso_length: float = 300.0,
    facing: str = "right",
    tilt: float = 0.0,
    scale: float = 1.0,
    offset: tuple[float, float] = (900.0, 800.0),
    annotations: tuple[str, ...] = (),
    shuffle: bool = False,
    reverse: bool = False,
    joint_slack: float = 0.0,
    sloppy: float = 0.0,
) -> SyntheticDrawing:
    """A drawing of a quadruped with known parts and joints.

    ``styles`` are picked at random for the links not fixed by ``torso_style``
    and ``head_style`` (None: random too). ``tilt`` degrees rotate the whole
    drawing; ``joint_slack`` (torso lengths) moves leg links apart (> 0, gaps)
    or into each other (< 0, overlaps) at random up to that much.
    ``sloppy`` (0 to 1 or so) draws less carefully: bent lines, unclosed or
    overlapping ellipses, shakier strokes, necks and tails that stop short of
    the body or run into it, gaps and overlaps between leg links.
    ``annotations`` kinds: ``ear``, ``whisker``, ``eye``, ``stripe``; they are
    drawn at random moments when ``shuffle`` is true, else after the links.
    """
    p = proportions or PRESETS["cat"]
    joint_slack = max(joint_slack, 0.03 * sloppy)
    unit = torso_length
    rear = _leg(0.0, tuple(v * unit for v in p.rear), fore=False, lean=p.lean, rng=rng)
    # Put the fore leg so that the shoulder is one torso length ahead of the hip.
    fore0 = _leg(0.0, tuple(v * unit for v in p.fore), fore=True, lean=p.lean, rng=rng)
    shift = np.array([rear["top"][0] + unit - fore0["top"][0], 0.0])
    fore = {k: v + shift for k, v in fore0.items()}
    width = p.torso_thickness * unit
    torso_style = torso_style or str(rng.choice(STYLES))
    torso_half_width = width if torso_style != "line" else 0.0
    # The torso axis passes over both leg tops at the height of the torso's half width.
    hip_top, shoulder_top = rear["top"], fore["top"]
    axis = shoulder_top - hip_top
    axis = axis / np.linalg.norm(axis)
    normal_up = np.array([axis[1], -axis[0]])  # perpendicular, pointing up (y down)
    overhang_r, overhang_f = p.overhang_rear * unit, p.overhang_front * unit
    half_length = (unit + overhang_r + overhang_f) / 2

    def depth_at(along_from_hip: float) -> float:
        """Half width of the torso ellipse at a distance along its axis from the hip."""
        dx = along_from_hip - (half_length - overhang_r)
        return torso_half_width * float(np.sqrt(max(0.0, 1 - (dx / half_length) ** 2)))

    hip_depth, shoulder_depth = depth_at(0.0), depth_at(unit)
    axis_origin = hip_top + normal_up * hip_depth  # on the torso axis above the hip

    def on_axis(top: np.ndarray, upward: np.ndarray) -> np.ndarray:
        """Where the line from the leg top along ``upward`` crosses the torso axis."""
        offset_ = top - axis_origin
        across = offset_ @ normal_up
        along_up = upward @ normal_up
        return top - upward * (across / along_up)

    joints: dict[str, np.ndarray] = {}
    for prefix, leg, _top_name, depth in (
        ("fore", fore, "shoulder", shoulder_depth),
        ("rear", rear, "hip", hip_depth),
    ):
        upward = leg["top"] - leg["elbow"]
        upward = upward / np.linalg.norm(upward)
        slack = rng.uniform(-abs(joint_slack), abs(joint_slack)) * unit
        if torso_style == "line":
            # A line torso: the leg starts near the line, a little above or below.
            start = on_axis(leg["top"], upward) - upward * slack
        else:
            start = leg["top"] - upward * slack * 0.5
        del depth
        crossing = on_axis(start, upward)
        joints[f"{prefix}_axis"] = crossing
        # The leg's top joint is its drawn top end, unless it starts above the axis.
        below = (start - crossing) @ (-upward)
        joints[f"{prefix}_top"] = start if below > 0 else crossing
        joints[f"{prefix}_start"] = start
        second = "elbow" if prefix == "fore" else "knee"
        third = "wrist" if prefix == "fore" else "hock"
        joints[f"{prefix}_{second}"] = leg["elbow"]
        joints[f"{prefix}_{third}"] = leg["wrist"]
        joints[f"{prefix}_toe"] = leg["toe"]
        joints[f"{prefix}_toes_end"] = leg["toes_end"]
    root, spine_3 = joints["rear_axis"], joints["fore_axis"]
    torso_axis = (spine_3 - root) / np.linalg.norm(spine_3 - root)
    torso_up = np.array([torso_axis[1], -torso_axis[0]])
    torso_rear_end = root - torso_axis * overhang_r
    torso_front_end = spine_3 + torso_axis * overhang_f
    torso_centre = (torso_rear_end + torso_front_end) / 2
    joints["torso_width"] = np.array([torso_half_width, 0.0])

    def on_outline(angle_degrees: float) -> np.ndarray:
        a = np.radians(angle_degrees)
        return (
            torso_centre
            + torso_axis * half_length * np.cos(a)
            + torso_up * torso_half_width * np.sin(a)
        )

    neck_base = on_outline(rng.uniform(20, 45)) if torso_style != "line" else torso_front_end
    neck_direction = _unit(p.neck_angle)
    head = neck_base + p.neck_length * unit * neck_direction
    head_direction = _unit(p.head_angle)
    head_end = head + p.head_length * unit * head_direction
    tail_base = on_outline(rng.uniform(150, 175)) if torso_style != "line" else torso_rear_end
    tail_direction = _unit(180.0 - p.tail_angle)
    tail_end = tail_base + p.tail_length * unit * tail_direction
    head_style = head_style or str(rng.choice(STYLES))
    joints["head_width"] = np.array([p.head_thickness * p.head_length * unit / 2, 0.0])
    joints.update(
        root=root,
        spine_3=spine_3,
        neck=neck_base,
        head=head,
        head_end=head_end,
        tail_1=tail_base,
        tail_end=tail_end,
    )

    def style_for(part: str) -> str:
        if part == "torso":
            return torso_style
        if part == "head":
            return head_style
        return str(rng.choice(styles))

    links: dict[str, tuple[np.ndarray, np.ndarray, float]] = {
        "torso": (torso_rear_end, torso_front_end, torso_half_width),
        "head": (head, head_end, joints["head_width"][0]),
        "neck": (neck_base, head, 0.05 * unit),
        "tail": (tail_base, tail_end, 0.04 * unit),
    }
    for prefix, names in (
        ("fore", ("elbow", "wrist", "toe")),
        ("rear", ("knee", "hock", "toe")),
    ):
        chain = [joints[f"{prefix}_start"]] + [joints[f"{prefix}_{n}"] for n in names]
        chain.append(joints[f"{prefix}_toes_end"])
        for part, a, b in zip(("upper", "lower", "heel", "toes"), chain, chain[1:], strict=False):
            if part != "upper" and joint_slack:
                # Gaps or overlaps between leg links, along the link.
                length = float(np.linalg.norm(b - a))
                d = (b - a) / length
                shift = rng.uniform(-abs(joint_slack), abs(joint_slack)) * unit * 0.3
                # An overlap longer than a good part of the link itself is a stroke
                # drawn over its neighbour (a duplicate), not a sloppy joint; a gap longer
                # than most of the link would leave no link.
                a = a + d * float(np.clip(shift, -0.4 * length, 0.6 * length))
            links[f"{prefix}_{part}"] = (a, b, 0.03 * unit)

    strokes_by_part: dict[str, np.ndarray] = {}
    for part in PART_NAMES:
        a, b, w = links[part]
        style = style_for(part)
        if style == "line" and part == "torso":
            w = 0.0
        if sloppy and part in ("neck", "tail"):
            # Necks and tails that stop short of the body or run into it.
            direction = (b - a) / np.linalg.norm(b - a)
            a = a + direction * rng.uniform(-0.04, 0.04) * sloppy * unit
            links[part] = (a, b, w)
        strokes_by_part[part] = _link_points(a, b, style, max(w, 0.02 * unit), rng, sloppy)
    if torso_style == "line":
        strokes_by_part["torso"] = _link_points(torso_rear_end, torso_front_end, "line", 0, rng)

    annotation_points: list[tuple[np.ndarray, str]] = [
        _annotation_points(kind, joints, unit, rng) for kind in annotations
    ]

    neck_base, tail_base = links["neck"][0], links["tail"][0]
    named = {
        "root": root,
        "spine_1": root + (spine_3 - root) / 3,
        "spine_2": root + (spine_3 - root) * 2 / 3,
        "spine_3": spine_3,
        "neck": neck_base,
        "head": head,
        "tail_1": tail_base,
        "tail_2": tail_base + (tail_end - tail_base) * 0.25,
        "tail_3": tail_base + (tail_end - tail_base) * 0.5,
        "tail_4": tail_base + (tail_end - tail_base) * 0.75,
    }
    for side in ("near", "far"):
        named[f"fore_{side}_shoulder"] = joints["fore_top"]
        named[f"fore_{side}_elbow"] = joints["fore_elbow"]
        named[f"fore_{side}_wrist"] = joints["fore_wrist"]
        named[f"fore_{side}_toe"] = joints["fore_toe"]
        named[f"rear_{side}_hip"] = joints["rear_top"]
        named[f"rear_{side}_knee"] = joints["rear_knee"]
        named[f"rear_{side}_hock"] = joints["rear_hock"]
        named[f"rear_{side}_toe"] = joints["rear_toe"]
    true_joints = np.array([named[n] for n in JOINT_NAMES])
    end_positions = {
        "head_end": head_end,
        "tail_end": tail_end,
        "fore_near_toes_end": joints["fore_toes_end"],
        "fore_far_toes_end": joints["fore_toes_end"],
        "rear_near_toes_end": joints["rear_toes_end"],
        "rear_far_toes_end": joints["rear_toes_end"],
    }
    true_ends = np.array([end_positions[n] for n in END_NAMES])

    # Order: links in the report's order, annotations after (or anywhere when shuffled).
    items: list[tuple[str, np.ndarray]] = [(part, strokes_by_part[part]) for part in PART_NAMES]
    items += [(f"annotation:{part}", points) for points, part in annotation_points]
    order = rng.permutation(len(items)) if shuffle else np.arange(len(items))
    items = [items[i] for i in order]

    angle = np.radians(tilt)
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    mirror = np.array([1.0 if facing == "right" else -1.0, 1.0])
    pivot = torso_centre

    def place(points: np.ndarray) -> np.ndarray:
        q = (np.asarray(points, dtype=float) - pivot) @ rotation.T
        return q * mirror * scale + np.asarray(offset, dtype=float)

    strokes: list[Stroke] = []
    parts: dict[str, int] = {}
    bound: dict[int, str] = {}
    t = 0.0
    for index, (name, points) in enumerate(items):
        placed = place(points)
        if reverse and rng.random() < 0.5:
            placed = placed[::-1]
        times = t + np.arange(len(placed)) / 200.0
        strokes.append(Stroke.from_points(placed, times))
        t = float(times[-1]) + 0.4
        if name.startswith("annotation:"):
            bound[index] = name.split(":", 1)[1]
        else:
            parts[name] = index
    return SyntheticDrawing(
        strokes=strokes,
        parts=parts,
        annotations=bound,
        facing=facing,
        joints=place(true_joints),
        ends=place(true_ends),
        torso_length=unit * scale,
        description={"torso_style": torso_style, "head_style": head_style},
    )
