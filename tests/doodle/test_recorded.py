"""Doodles from recordings: the example session's motion phase, and real device recordings."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kiosk.doodle.interpret import interpret, interpret_partial
from kiosk.doodle.model import MOTION_TYPES
from tests.characters import make_cat

REPO = Path(__file__).resolve().parents[2]
CAT = make_cat()


def test_the_example_sessions_motion_phase_is_a_walk() -> None:
    session_module = pytest.importorskip("kiosk.files.session")
    session = session_module.read_session(REPO / "examples" / "session.jsonl")
    doodle = session.strokes("motion")
    # Arcs with their low points 100 px above the cat's ground line and tops 160 px up.
    (walk,) = interpret(doodle, CAT, surface=(1920, 1080))
    assert walk.type == "walk"
    assert walk.t_start == 0.0
    assert walk.duration == pytest.approx(doodle[-1].times[-1] - doodle[0].times[0], abs=0.01)
    assert walk.x_start == pytest.approx(600, abs=5) and walk.x_end == pytest.approx(1316, abs=5)
    assert walk.extra["steps"] == 3  # low points at x 840 and 1080


def _recordings(data: Path) -> list[Path]:
    return sorted(p for p in data.glob("*/*") if p.suffix in (".hid", ".events", ".ev"))


def test_real_device_recordings_read_as_doodles_without_surprises(device_data: Path) -> None:
    from kiosk.errors import UnusableInput
    from kiosk.files.drawing import read_drawing

    read_any = False
    for path in _recordings(device_data):
        try:
            strokes = read_drawing(path)
        except NotImplementedError:
            pytest.skip("kiosk.files.drawing.read_drawing is not built yet")
        except UnusableInput:
            continue  # a recording in which the pen never touches
        read_any = True
        duration = strokes[-1].times[-1] - strokes[0].times[0]
        reading = interpret_partial(strokes, CAT, surface=(1920, 1080), finished=True)
        assert reading.problem is None, path.name
        assert not reading.last_may_grow
        assert (reading.hint is None) == bool(reading.segments)
        for segment in reading.segments:
            assert segment.type in MOTION_TYPES
            assert 0.0 <= segment.t_start < segment.t_end <= duration + 0.01
            assert segment.direction in (1.0, -1.0)
        starts = [s.t_start for s in reading.segments]
        assert starts == sorted(starts)
        again = interpret_partial(strokes, CAT, surface=(1920, 1080), finished=True)
        assert [s.to_json() for s in again] == [s.to_json() for s in reading]
        for one, other in zip(reading.segments, reading.segments[1:], strict=False):
            assert not (one.type == other.type == "stand" and np.isclose(one.t_end, other.t_start))
    assert read_any
