"""The contact table is the dense computation's, bit for bit, however it is computed and kept.

:func:`kiosk.sketch.geometry.contact_table` works in blocks of links,
reduces over a leading axis and keeps its last few tables (issue 14: a pen-up
asked for the same table up to nine times). :func:`dense_contacts` below is
the table computed in the plainest way, all samples against all samples at
once, as the module first did; on random strokes (dots, lines, loops,
duplicates, far apart or on top of each other) every array must be the same
to the last bit, whatever the block size.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.distance import cdist

from kiosk.sketch import geometry
from kiosk.sketch.geometry import (
    Contacts,
    LinkGeometry,
    _ellipse_distance,
    _local,
    contact_table,
    forget_contacts,
    link_geometries,
)
from kiosk.strokes import Stroke

FIELDS = ("gap", "meeting", "position", "inside", "point_distance", "end_side")


def dense_contacts(links: Sequence[LinkGeometry]) -> Contacts:
    """The contact table with every sample-to-sample distance at once: ``(L * M)^2`` floats."""
    count = len(links)
    samples = np.stack([link.samples for link in links])
    per_link = samples.shape[1]
    flat = samples.reshape(-1, 2)
    centres = np.stack([link.centre for link in links])
    frames = np.stack([np.stack([link.axis, link.normal]) for link in links])
    halves = np.array([[link.half_length, link.half_width] for link in links])
    ends = np.stack([link.ends for link in links])
    squared = cdist(flat, flat, "sqeuclidean").reshape(count, per_link, count, per_link)
    distance = np.sqrt(squared.min(axis=3))
    box = _ellipse_distance(_local(flat, centres, frames), halves).reshape(count, per_link, count)
    end_points = cdist(ends.reshape(-1, 2), flat).reshape(count, 2, count, per_link).min(axis=3)
    area = np.array([link.area_like for link in links])
    distance[:, :, area] = np.minimum(distance[:, :, area], box[:, :, area])
    inside = (box <= 1e-9).mean(axis=1)
    one_way = distance.min(axis=1)
    gap = np.minimum(one_way, one_way.T)
    lengths = np.array([link.length for link in links])
    slack = 0.04 * np.minimum(lengths[:, None], lengths[None, :]) + 1e-6
    near = distance <= (gap + slack)[:, None, :]
    sums = np.einsum("amb,amd->abd", near.astype(np.float64), samples)
    counts = near.sum(axis=1).astype(np.float64)
    total = counts + counts.T
    meeting = (sums + sums.transpose(1, 0, 2)) / np.maximum(total, 1.0)[:, :, None]
    along = np.einsum("abk,ak->ab", meeting - centres[:, None, :], frames[:, 0, :])
    position = along / np.maximum(halves[:, :1], 1e-9)
    end_area = _ellipse_distance(_local(ends.reshape(-1, 2), centres, frames), halves).reshape(
        count, 2, count
    )
    end_distance = np.where(area[None, None, :], np.minimum(end_points, end_area), end_points)
    first, second = end_distance[:, 0, :], end_distance[:, 1, :]
    end_side = (first - second) / np.maximum(first + second, 1e-9)
    np.fill_diagonal(gap, np.inf)
    return Contacts(gap, meeting, position, inside, distance, end_side)


@st.composite
def drawings(draw: st.DrawFn) -> list[Stroke]:
    """1-14 strokes: random walks, straight lines, closed loops, dots, and repeats of them."""
    count = draw(st.integers(min_value=1, max_value=14))
    seed = draw(st.integers(min_value=0, max_value=2**32 - 1))
    spread = draw(st.sampled_from([50.0, 400.0, 2000.0]))
    rng = np.random.default_rng(seed)
    strokes: list[Stroke] = []
    for _ in range(count):
        kind = draw(st.sampled_from(["walk", "line", "loop", "dot", "repeat"]))
        start = rng.uniform(0.0, spread, 2)
        size = int(rng.integers(2, 40))
        if kind == "repeat" and strokes:
            strokes.append(strokes[int(rng.integers(len(strokes)))])
            continue
        if kind == "dot":
            points = np.repeat(start[None, :], int(rng.integers(1, 4)), axis=0)
        elif kind == "line":
            points = start + np.outer(np.linspace(0.0, 1.0, size), rng.normal(0.0, spread / 4, 2))
        elif kind == "loop":
            angle = np.linspace(0.0, 2 * np.pi, size)
            radii = rng.uniform(5.0, spread / 4, 2)
            points = start + np.stack([radii[0] * np.cos(angle), radii[1] * np.sin(angle)], 1)
        else:
            points = start + np.cumsum(rng.normal(0.0, spread / 40, (size, 2)), axis=0)
        strokes.append(Stroke.from_points(points))
    return strokes


@settings(max_examples=150, deadline=None)
@given(drawn=drawings(), block_bytes=st.sampled_from([1, 50_000, 64 * 1024 * 1024]))
def test_the_table_is_the_dense_tables_bit_for_bit(drawn: list[Stroke], block_bytes: int) -> None:
    links = link_geometries(drawn)
    expected = dense_contacts(links)
    forget_contacts()
    original = geometry._BLOCK_BYTES
    geometry._BLOCK_BYTES = block_bytes  # one link per block, a few, all at once
    try:
        table = contact_table(links)
    finally:
        geometry._BLOCK_BYTES = original
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(table, name), getattr(expected, name), name)


def test_the_same_links_give_the_kept_table_read_only() -> None:
    rng = np.random.default_rng(3)
    strokes = [Stroke.from_points(rng.uniform(0, 500, (12, 2))) for _ in range(6)]
    forget_contacts()
    first = contact_table(link_geometries(strokes))
    # Links measured again from the same strokes are new objects with the same numbers.
    again = contact_table(link_geometries(strokes))
    assert again is first
    with pytest.raises(ValueError):
        first.gap[0, 1] = 0.0
    moved = [Stroke.from_points(s.points + 1.0) for s in strokes]
    assert contact_table(link_geometries(moved)) is not first
    forget_contacts()
    fresh = contact_table(link_geometries(strokes))
    assert fresh is not first
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(fresh, name), getattr(first, name), name)
