"""Synthetic motion doodles with known answers: segment types, timings, heights, footholds.

:class:`DoodleBuilder` draws one motion after another from where the pen is,
the way a visitor would (arcs through the walk band, bumps along the ground,
a tall arc, a loop, the pen held still), sampled like a tablet at ``rate``
Hz, optionally with jitter, hesitations, wavy ground contacts, pen lifts and
right to left; :meth:`DoodleBuilder.build` gives the strokes and the
segments the interpreter should find. :func:`random_doodle` draws a random
sequence for property tests and the benchmark.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kiosk.strokes import Stroke

__all__ = ["DoodleBuilder", "ExpectedSegment", "SyntheticDoodle", "random_doodle"]

GROUND_Y = 800.0
HEIGHT = 295.0
TORSO = 300.0


@dataclass
class ExpectedSegment:
    type: str
    t_start: float
    t_end: float
    x_start: float
    x_end: float
    direction: float
    apex_height: float | None = None
    apex_x: float | None = None
    footholds: tuple[float, ...] = ()


@dataclass
class SyntheticDoodle:
    strokes: list[Stroke]
    expected: list[ExpectedSegment]

    @property
    def types(self) -> list[str]:
        return [e.type for e in self.expected]


@dataclass
class DoodleBuilder:
    """Draws motions one after another; heights are pixels above the ground line.

    ``heading`` +1 draws toward +x, -1 right to left. ``speed`` is the pen's
    speed across, pixels per second. ``jitter`` the standard deviation of
    the pen's noise in pixels. ``irregular`` > 0 varies each arc's width and
    height by up to that fraction and moves its top off the middle by up to
    half of it, as a hand does.
    """

    x: float = 300.0
    height: float = 0.0
    heading: float = 1.0
    rate: float = 200.0
    speed: float = 500.0
    jitter: float = 0.0
    ground_y: float = GROUND_Y
    standing_height: float = HEIGHT
    seed: int = 0
    irregular: float = 0.0
    t: float = 0.0
    _x: list[float] = field(default_factory=list)
    _h: list[float] = field(default_factory=list)
    _t: list[float] = field(default_factory=list)
    _breaks: list[int] = field(default_factory=list)
    _drop: list[tuple[int, int]] = field(default_factory=list)
    expected: list[ExpectedSegment] = field(default_factory=list)
    _direction: float = 1.0

    def __post_init__(self) -> None:
        self._rng = np.random.default_rng(self.seed)
        self._x.append(self.x)
        self._h.append(self.height)
        self._t.append(self.t)
        # The test cat faces right: segments that do not travel keep that until one does.
        self._direction = 1.0

    # -- drawing primitives ------------------------------------------------------------

    def _emit(self, xs: np.ndarray, hs: np.ndarray, duration: float) -> None:
        """Append samples after the current one; ``xs``/``hs`` end where the pen goes."""
        count = max(1, round(duration * self.rate))
        u = np.arange(1, count + 1) / count
        source = np.linspace(0, 1, len(xs))
        self._x += list(np.interp(u, source, xs))
        self._h += list(np.interp(u, source, hs))
        self._t += list(self.t + u * duration)
        self.t += duration
        self.x, self.height = float(self._x[-1]), float(self._h[-1])

    def _vary(self, value: float) -> float:
        if self.irregular <= 0:
            return value
        return value * (1 + self._rng.uniform(-self.irregular, self.irregular))

    def _arc(
        self, length: float, apex: float, end_height: float, pause_at_top: float = 0.0
    ) -> tuple[float, float]:
        """An arc to ``end_height`` ``length`` across, its top ``apex`` high.

        The top is at the middle, or off it when drawing irregularly. Returns
        the (time, x) of the top.
        """
        top_at = 0.5
        if self.irregular > 0:
            top_at += self._rng.uniform(-self.irregular, self.irregular) / 2
        rising = np.linspace(0, 1, 101)
        falling = np.linspace(0, 1, 101)
        start_height = self.height
        rise_h = start_height + (apex - start_height) * np.sin(np.pi / 2 * rising)
        fall_h = end_height + (apex - end_height) * np.cos(np.pi / 2 * falling)
        rise_x = self.x + self.heading * length * top_at * rising
        fall_x = rise_x[-1] + self.heading * length * (1 - top_at) * falling
        rise_path = float(np.hypot(np.diff(rise_x), np.diff(rise_h)).sum())
        fall_path = float(np.hypot(np.diff(fall_x), np.diff(fall_h)).sum())
        scale = max(1.0, 0.15 * self.speed / max(rise_path + fall_path, 1e-9))
        t_top = self.t + scale * rise_path / self.speed
        x_top = float(rise_x[-1])
        self._emit(rise_x, rise_h, scale * rise_path / self.speed)
        if pause_at_top > 0:
            self.pause(pause_at_top)
        self._emit(fall_x, fall_h, scale * fall_path / self.speed)
        return t_top, x_top

    def pause(self, duration: float) -> None:
        """The pen slows to a stop in place for ``duration`` (a hesitation if short)."""
        self._emit(np.array([self.x, self.x]), np.array([self.height, self.height]), duration)

    def _drag(self, length: float, wave: float) -> None:
        """Along the ground for ``length``, wavy by ``wave`` pixels (staying in the band)."""
        u = np.linspace(0, 1, 60)
        xs = self.x + self.heading * length * u
        hs = wave * 0.5 * (1 - np.cos(2 * np.pi * 3 * u))
        self._emit(xs, hs, max(0.05, length / self.speed))

    def _begin(self) -> tuple[float, float]:
        return self.t, self.x

    def _record(self, kind: str, begin: tuple[float, float], **more: object) -> None:
        direction = float(more.pop("direction", self.heading))  # type: ignore[arg-type]
        self._direction = direction
        self.expected.append(
            ExpectedSegment(kind, begin[0], self.t, begin[1], self.x, direction, **more)
        )

    # -- motions ------------------------------------------------------------------------

    def walk(
        self, steps: int = 3, stride: float = 160.0, base: float = 0.3, lift: float = 0.3
    ) -> DoodleBuilder:
        """Arcs whose low points stay ``base`` H up and tops ``base + lift`` H up."""
        begin = self._begin()
        low, top = base * self.standing_height, (base + lift) * self.standing_height
        for _ in range(steps):
            self._arc(self._vary(stride), low + self._vary(top - low), low)
        self._record("walk", begin)
        return self

    def _bumps(
        self, kind: str, steps: int, stride: float, lift: float, contact: float, wave: float
    ) -> None:
        begin = self._begin()
        footholds: list[float] = []
        if self.height <= 0.02 * self.standing_height:
            footholds.append(self.x)
        top = lift * self.standing_height
        for step in range(steps):
            if contact and self.height <= 0.02 * self.standing_height and step > 0:
                self._drag(contact, wave)
            # From the air, the first bump still rises clearly before it comes down.
            lifted = max(self._vary(top), self.height + 0.2 * self.standing_height)
            self._arc(self._vary(stride), lifted, 0.0)
            if step + 1 < steps:
                footholds.append(self.x + self.heading * contact / 2 if contact else self.x)
            else:
                footholds.append(self.x)
        self._record(kind, begin, footholds=tuple(footholds))

    def trot(
        self,
        steps: int = 3,
        stride: float = 200.0,
        lift: float = 0.35,
        contact: float = 0.0,
        wave: float = 0.0,
    ) -> DoodleBuilder:
        """Bumps from the ground to the ground, ``stride`` apart, ``lift`` H high.

        ``contact`` > 0 drags the pen that far along the ground between bumps,
        ``wave`` pixels up and down; the foothold is the middle of the drag.
        """
        self._bumps("trot", steps, stride, lift, contact, wave)
        return self

    def gallop(
        self,
        steps: int = 3,
        stride: float = 450.0,
        lift: float = 0.5,
        contact: float = 0.0,
        wave: float = 0.0,
    ) -> DoodleBuilder:
        self._bumps("gallop", steps, stride, lift, contact, wave)
        return self

    def jump(
        self, length: float = 350.0, apex: float = 1.5, pause_at_top: float = 0.0
    ) -> DoodleBuilder:
        """A tall arc ``apex`` H high, ``length`` across, landing on the ground."""
        begin = self._begin()
        footholds = [self.x] if self.height <= 0.02 * self.standing_height else []
        top = apex * self.standing_height
        _, x_top = self._arc(length, top, 0.0, pause_at_top)
        footholds.append(self.x)
        self._record("jump", begin, apex_height=top, apex_x=x_top, footholds=tuple(footholds))
        return self

    def sit(self, size: float = 0.25) -> DoodleBuilder:
        """A loop ``2 * size`` H high drawn forward (a prolate trochoid), back to this height.

        The pen rises into it and falls out of it at 45 degrees, so that a
        ground touch before or after it is a clear low point.
        """
        begin = self._begin()
        lead = 0.1 * self.standing_height
        b = size * self.standing_height
        a = b / 2
        s = np.linspace(0, 2 * np.pi, 240)
        loop_x = self.x + self.heading * (lead + a * s + b * np.sin(s))
        # 40 samples along each 45-degree lead, about as many per pixel as along the loop.
        ramp = np.linspace(0, 1, 40, endpoint=False)
        xs = np.concatenate(
            (
                self.x + self.heading * lead * ramp,
                loop_x,
                loop_x[-1] + self.heading * lead * (ramp[1:] + ramp[1]),
            )
        )
        hs = self.height + np.concatenate(
            (lead * ramp, lead + b * (1 - np.cos(s)), lead * (1 - ramp[1:] - ramp[1]))
        )
        path = float(np.hypot(np.diff(xs), np.diff(hs)).sum())
        self._emit(xs, hs, path / self.speed)
        self._record("sit", begin, direction=self._direction)
        return self

    def stand(self, duration: float = 0.8) -> DoodleBuilder:
        """The pen held still (with jitter) for ``duration`` seconds."""
        begin = self._begin()
        self.pause(duration)
        self._record("stand", begin, direction=self._direction)
        return self

    def lift(self, duration: float = 0.8) -> DoodleBuilder:
        """The pen lifted for ``duration`` and put down where it was: a stand."""
        begin = self._begin()
        self._breaks.append(len(self._t))
        self.t += duration
        self._x.append(self.x)
        self._h.append(self.height)
        self._t.append(self.t)
        self._record("stand", begin, direction=self._direction)
        return self

    def break_stroke(self, gap_samples: int = 10) -> DoodleBuilder:
        """End the stroke in the middle of what comes next: ``gap_samples`` are not drawn."""
        self._drop.append((len(self._t) + 5, gap_samples))
        return self

    # -- output -------------------------------------------------------------------------

    def build(self) -> SyntheticDoodle:
        x = np.asarray(self._x)
        y = self.ground_y - np.asarray(self._h)
        t = np.asarray(self._t)
        if self.jitter > 0:
            x = x + self._rng.normal(0, self.jitter, len(x))
            y = y + self._rng.normal(0, self.jitter, len(y))
        keep = np.ones(len(t), dtype=bool)
        cuts = set(self._breaks)
        for first, count in self._drop:
            keep[first : first + count] = False
            cuts.add(first + count)
        strokes: list[Stroke] = []
        bounds = sorted(c for c in cuts if 0 < c < len(t))
        for a, b in zip([0, *bounds], [*bounds, len(t)], strict=True):
            index = np.arange(a, b)[keep[a:b]]
            if len(index):
                strokes.append(Stroke.from_points(np.c_[x[index], y[index]], t[index]))
        return SyntheticDoodle(strokes, list(self.expected))


MOTIONS = ("walk", "trot", "gallop", "jump", "sit", "stand")


def random_doodle(
    seed: int,
    length: int | None = None,
    jitter: float = 1.5,
    right_to_left: bool | None = None,
    hesitations: bool = True,
    rate: float = 200.0,
    speed: tuple[float, float] = (400.0, 800.0),
    irregular: float = 0.0,
) -> SyntheticDoodle:
    """A random sequence of 1-4 motions, drawn the way visitors draw, with known answers.

    ``jitter`` pixels of pen noise, sampled at ``rate`` Hz, the pen moving
    at a speed drawn from ``speed`` (pixels per second), arcs varied by
    ``irregular`` (see :class:`DoodleBuilder`).
    """
    rng = np.random.default_rng(seed)
    count = int(rng.integers(1, 5)) if length is None else length
    heading = -1.0 if (rng.random() < 0.3 if right_to_left is None else right_to_left) else 1.0
    builder = DoodleBuilder(
        x=1400.0 if heading < 0 else 200.0,
        heading=heading,
        speed=float(rng.uniform(*speed)),
        rate=rate,
        irregular=irregular,
        jitter=jitter,
        seed=seed,
    )
    previous = ""
    for _ in range(count):
        # Motions of one kind in a row are one segment, except jumps (one arc each).
        choices = [m for m in MOTIONS if m != previous or m == "jump"]
        if previous in ("", "stand"):
            choices = [m for m in choices if m != "stand"]
        motion = str(rng.choice(choices))
        pause = float(rng.uniform(0.05, 0.2)) if hesitations and rng.random() < 0.3 else 0.0
        if motion == "walk":
            builder.walk(
                steps=int(rng.integers(2, 5)),
                stride=float(rng.uniform(110, 250)),
                base=float(rng.uniform(0.2, 0.35)),
                lift=float(rng.uniform(0.2, 0.4)),
            )
        elif motion in ("trot", "gallop"):
            wavy = rng.random() < 0.3
            getattr(builder, motion)(
                steps=int(rng.integers(2, 5)),
                # A trot's touches must stay clearly under the gallop spacing (1.2 torso
                # = 360 px) even with irregular arcs (+15%) and a wavy contact (+50 px).
                stride=float(rng.uniform(130, 250) if motion == "trot" else rng.uniform(440, 600)),
                lift=float(rng.uniform(0.25, 0.5) if motion == "trot" else rng.uniform(0.35, 0.7)),
                contact=float(rng.uniform(20, 50)) if wavy else 0.0,
                wave=float(rng.uniform(3, 10)) if wavy else 0.0,
            )
        elif motion == "jump":
            builder.jump(
                length=float(rng.uniform(200, 500)),
                apex=float(rng.uniform(1.3, 2.0)),
                pause_at_top=pause,
            )
        elif motion == "sit":
            builder.sit(size=float(rng.uniform(0.2, 0.35)))
        else:
            if rng.random() < 0.5:
                builder.stand(float(rng.uniform(0.6, 1.5)))
            else:
                builder.lift(float(rng.uniform(0.6, 1.5)))
        if rng.random() < 0.2:
            builder.break_stroke(int(rng.integers(3, 12)))
        previous = motion
    return builder.build()
