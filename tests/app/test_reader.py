"""The drawing read off the loop thread (issue 14): newest version wins, a deadline, same result.

The live kiosk hands its strokes to :class:`~kiosk.app.reader.SketchReader`
at each pen-up and takes the reading on a later tick, so no tick waits for
the recogniser; the visit then goes the way it goes in line. A stroke past
the per-visit cap is not kept and the visitor is told why.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence

import pygame

from kiosk.app.reader import SketchReader
from kiosk.app.state import Phase
from kiosk.app.visit import MAX_VISIT_STROKES, KioskApp
from kiosk.errors import NotInterpretable
from kiosk.sketch.progress import SketchProgress, describe_progress
from kiosk.strokes import Stroke
from tests.app.conftest import CAT_OFFSET, CAT_SCALE, SIZE, small_config
from tests.app.visitor import CatPipeline, Visitor


def _progress(strokes: Sequence[Stroke]) -> tuple[SketchProgress, BaseException | None, None]:
    return describe_progress(list(strokes)), None, None


def _dot(k: int) -> Stroke:
    return Stroke.from_points([[10.0 + k, 10.0], [12.0 + k, 11.0]])


def test_the_newest_version_is_read_and_an_overtaken_one_dropped() -> None:
    gate = threading.Event()
    seen: list[int] = []

    def job(strokes: Sequence[Stroke]) -> tuple[SketchProgress, BaseException | None, None]:
        gate.wait(5.0)
        seen.append(len(strokes))
        return _progress(strokes)

    reader = SketchReader(job)
    try:
        reader.submit(1, [_dot(0)])
        reader.submit(2, [_dot(0), _dot(1)])
        reader.submit(3, [_dot(0), _dot(1), _dot(2)])
        gate.set()
        assert reader.wait(5.0)
        reading = reader.poll()
        assert reading is not None and reading.version == 3
        assert reading.progress is not None and len(reading.progress.labels) == 3
        assert seen[-1] == 3 and 2 not in seen  # version 2 was overtaken before it started
    finally:
        reader.close()


def test_a_reading_past_its_deadline_is_given_up_once() -> None:
    now = [0.0]
    started = threading.Event()
    release = threading.Event()

    def slow(strokes: Sequence[Stroke]) -> tuple[SketchProgress, BaseException | None, None]:
        started.set()
        release.wait(5.0)
        return _progress(strokes)

    reader = SketchReader(slow, deadline=2.0, clock=lambda: now[0])
    try:
        reader.submit(1, [_dot(0)])
        assert started.wait(5.0)
        assert reader.poll() is None  # within its deadline
        now[0] = 2.5
        late = reader.poll()
        assert late is not None and late.timed_out and late.version == 1
        assert reader.poll() is None  # said once
        release.set()
        assert reader.wait(5.0)
        assert reader.poll() is None  # its late result is dropped
    finally:
        reader.close()


def _visit(background: bool) -> tuple[KioskApp, Visitor]:
    app = KioskApp(
        small_config(),
        SIZE,
        now=0.0,
        pipeline=CatPipeline(CAT_SCALE, CAT_OFFSET),
        background_reading=background,
        use_gallery=False,
    )
    return app, Visitor(app, surface=pygame.Surface(SIZE), scale=CAT_SCALE, offset=CAT_OFFSET)


def test_a_visit_read_in_the_background_goes_as_in_line() -> None:
    results = []
    for background in (False, True):
        app, visitor = _visit(background)
        for stroke in visitor.cat.strokes:
            visitor.stroke(stroke.points)
            visitor.wait(0.05)
            if app._reader is not None:
                app._reader.wait(10.0)  # the worker's reading is there by the next tick
                visitor.tick()
        results.append((app.phase, app.character is not None, app.progress.labels))
    assert results[0] == results[1]
    assert results[0][0] is Phase.DECORATE


def test_a_failure_found_by_the_worker_is_shown_without_a_second_try() -> None:
    class Refusing(CatPipeline):
        calls = 0

        def progress(self, strokes, settings=None):  # type: ignore[no-untyped-def]
            return SketchProgress((None,) * len(strokes), min(12, len(strokes)), (), None)

        def recognize(self, strokes, *args, **kwargs):  # type: ignore[no-untyped-def]
            type(self).calls += 1
            raise NotInterpretable("Draw the legs standing on the ground.", "not_standing")

    app = KioskApp(
        small_config(),
        SIZE,
        now=0.0,
        pipeline=Refusing(CAT_SCALE, CAT_OFFSET),
        background_reading=True,
        use_gallery=False,
    )
    visitor = Visitor(app, scale=CAT_SCALE, offset=CAT_OFFSET)
    for stroke in visitor.cat.strokes:
        visitor.stroke(stroke.points)
        visitor.wait(0.05)
    assert app._reader is not None
    app._reader.wait(10.0)
    visitor.tick()
    assert app.phase is Phase.DRAW
    assert app.hint == "Draw the legs standing on the ground."
    calls = Refusing.calls
    visitor.wait(0.1)
    assert Refusing.calls == calls  # the loop thread did not recognise again


def test_strokes_past_the_cap_are_not_kept_and_the_visitor_is_told() -> None:
    app, visitor = _visit(False)
    visitor.draw_cat()
    for k in range(MAX_VISIT_STROKES + 5 - len(app.strokes)):
        visitor.stroke([[900.0 + (k % 20) * 8, 100.0 + k], [905.0 + (k % 20) * 8, 104.0 + k]])
        visitor.wait(0.05)
    assert len(app.strokes) == MAX_VISIT_STROKES
    assert app.hint is not None and "strokes" in app.hint
