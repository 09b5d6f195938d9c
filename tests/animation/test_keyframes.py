"""Catmull-Rom key-frame interpolation passes through its keys and stays smooth."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.animation.keyframes import KeyFrames, catmull_rom

_keys = st.lists(st.tuples(st.floats(0.05, 2.0), st.floats(-3.0, 3.0)), min_size=2, max_size=8)


@settings(max_examples=100, deadline=None)
@given(_keys)
def test_passes_through_every_key(keys: list[tuple[float, float]]) -> None:
    times = np.cumsum([k[0] for k in keys])
    values = np.array([k[1] for k in keys])
    assert np.allclose(catmull_rom(times, values, times), values, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(_keys)
def test_holds_the_ends_and_is_continuous(keys: list[tuple[float, float]]) -> None:
    times = np.cumsum([k[0] for k in keys])
    values = np.array([k[1] for k in keys])
    outside = catmull_rom(times, values, np.array([times[0] - 1.0, times[-1] + 1.0]))
    assert np.allclose(outside, [values[0], values[-1]])
    dense = np.linspace(times[0], times[-1], 2001)
    curve = catmull_rom(times, values, dense)
    # A cubic Hermite curve with finite tangents has bounded jumps between close samples.
    slope_bound = 4.0 * np.abs(np.diff(values)).max() / np.diff(times).min() + 1e-9
    assert np.abs(np.diff(curve)).max() <= slope_bound * (dense[1] - dense[0]) * 1.01


def test_evenly_spaced_line_is_reproduced_inside() -> None:
    times = np.arange(6.0)
    values = np.c_[2.0 * times + 1.0, -times]
    inside = np.linspace(1.0, 4.0, 31)
    assert np.allclose(catmull_rom(times, values, inside), np.c_[2 * inside + 1, -inside])


def test_track_of_unsorted_keys() -> None:
    track = KeyFrames.of([(1.0, [1.0]), (0.0, [0.0]), (2.0, [0.0])])
    assert np.allclose(track.sample(np.array([0.0, 1.0, 2.0]))[:, 0], [0.0, 1.0, 0.0])
    assert track.sample(np.array([0.5]))[0, 0] > 0.3
