"""The mouse and touch fallback: pygame events posted under the dummy driver become pen samples."""

from __future__ import annotations

from collections.abc import Iterator

import pygame
import pytest
from hypothesis import given
from hypothesis import strategies as st

from drivers.mouse import PointerInput, SurfaceMapping
from drivers.sample import BUTTON_BARREL, PenSample


@pytest.fixture
def display() -> Iterator[None]:
    pygame.display.init()
    pygame.display.set_mode((320, 240))
    pygame.event.clear()
    yield
    pygame.display.quit()


def through_pygame(pointer: PointerInput, events: list[pygame.event.Event]) -> list[PenSample]:
    pygame.event.clear()
    for event in events:
        pygame.event.post(event)
    samples = []
    for event in pygame.event.get():
        converted = pointer.convert(event)
        if converted is not None:
            samples.append(converted)
    return samples


def test_press_drag_release_is_one_stroke(display: None) -> None:
    pointer = PointerInput((320, 240), clock=lambda: 5.0)
    samples = through_pygame(
        pointer,
        [
            pygame.event.Event(pygame.MOUSEMOTION, pos=(10, 10), rel=(0, 0), buttons=(0, 0, 0)),
            pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(12, 10), button=1),
            pygame.event.Event(pygame.MOUSEMOTION, pos=(20, 30), rel=(8, 20), buttons=(1, 0, 0)),
            pygame.event.Event(pygame.MOUSEBUTTONUP, pos=(21, 31), button=1),
            pygame.event.Event(pygame.KEYDOWN, key=pygame.K_a),
        ],
    )
    assert [(s.x, s.y, s.tip_down, s.pressure) for s in samples] == [
        (10, 10, False, 0.0),
        (12, 10, True, 1.0),
        (20, 30, True, 1.0),
        (21, 31, False, 0.0),
    ]
    assert all(s.source == "mouse" and s.time == 5.0 for s in samples)


def test_right_button_sets_barrel_bit_and_wheel_is_ignored(display: None) -> None:
    pointer = PointerInput((320, 240))
    samples = through_pygame(
        pointer,
        [
            pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(5, 5), button=3),
            pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(5, 5), button=4),
            pygame.event.Event(pygame.MOUSEBUTTONUP, pos=(5, 5), button=3),
        ],
    )
    assert [s.buttons for s in samples] == [BUTTON_BARREL, 0]
    assert not any(s.tip_down for s in samples)


def test_finger_is_mapped_and_touch_mouse_events_are_ignored(display: None) -> None:
    pointer = PointerInput((320, 240))
    touch = {"touch_id": 1, "dx": 0.0, "dy": 0.0, "pressure": 1.0}
    samples = through_pygame(
        pointer,
        [
            pygame.event.Event(pygame.FINGERDOWN, finger_id=7, x=0.5, y=0.25, **touch),
            pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(160, 60), button=1, touch=True),
            pygame.event.Event(pygame.FINGERDOWN, finger_id=8, x=0.9, y=0.9, **touch),
            pygame.event.Event(pygame.FINGERMOTION, finger_id=8, x=0.8, y=0.8, **touch),
            pygame.event.Event(pygame.FINGERMOTION, finger_id=7, x=0.25, y=0.5, **touch),
            pygame.event.Event(pygame.FINGERUP, finger_id=7, x=0.25, y=0.5, **touch),
        ],
    )
    assert [(s.x, s.y, s.tip_down) for s in samples] == [
        (160.0, 60.0, True),
        (80.0, 120.0, True),
        (80.0, 120.0, False),
    ]
    assert not pointer.pressed


def test_window_larger_than_surface_is_scaled_and_letterboxed() -> None:
    # A 1920x1080 surface in a 1000x1000 window: scale 1000/1920, bars above and below.
    pointer = PointerInput((1920, 1080), (1000, 1000))
    event = pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(500, 500), button=1)
    result = pointer.convert(event)
    assert result is not None
    assert result.x == pytest.approx(960, abs=1e-6)
    assert result.y == pytest.approx(540, abs=1e-6)
    corner = pointer.convert(
        pygame.event.Event(pygame.MOUSEMOTION, pos=(0, 0), rel=(0, 0), buttons=(1, 0, 0))
    )
    assert corner is not None  # the bar above the surface is clamped onto its top edge
    assert corner.x == pytest.approx(0.0, abs=1e-6)
    assert corner.y == 0.0


@given(
    surface=st.tuples(st.integers(320, 4000), st.integers(240, 3000)),
    window=st.tuples(st.integers(100, 4000), st.integers(100, 3000)),
    fx=st.floats(0, 1),
    fy=st.floats(0, 1),
)
def test_mapping_round_trips_inside_the_shown_rectangle(
    surface: tuple[int, int], window: tuple[int, int], fx: float, fy: float
) -> None:
    mapping = SurfaceMapping.fit(surface, window)
    sx, sy = fx * (surface[0] - 1), fy * (surface[1] - 1)
    wx, wy = mapping.offset_x + sx * mapping.scale, mapping.offset_y + sy * mapping.scale
    back = mapping.window_to_surface(wx, wy)
    assert back[0] == pytest.approx(sx, abs=1e-6)
    assert back[1] == pytest.approx(sy, abs=1e-6)
    assert mapping.scale * surface[0] <= window[0] + 1e-9
    assert mapping.scale * surface[1] <= window[1] + 1e-9
