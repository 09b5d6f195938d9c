"""Geometry of the links of a drawing: principal axes, oriented boxes, and where links touch.

Section 5.1 of the report, step 1: for each stroke the principal axes (PCA of
its points) and an oriented bounding box along them. Every stroke is first
resampled evenly along its path, so the axes depend on the shape drawn and not
on how fast the pen moved, and the result is the same whichever way or in
whichever order the strokes were drawn.

:func:`contact_table` measures, for every pair of strokes, how far apart they
are and where they meet. A closed or filled stroke (an ellipse, a scribble)
stands for the area it encloses, so a leg that starts inside the body's
ellipse touches it; an open stroke (a line, an arc) is only its points.

Pure: numpy and scipy only; never changes the strokes it is given. The last
few contact tables are kept (the same links give the same, read-only table),
until :func:`forget_contacts`.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from functools import cached_property

import numpy as np
from scipy.spatial.distance import cdist

from kiosk.strokes import Stroke

__all__ = [
    "SAMPLES_PER_LINK",
    "Contacts",
    "LinkGeometry",
    "aligned",
    "contact_table",
    "forget_contacts",
    "levelled",
    "link_geometries",
    "link_geometry",
    "resample",
]

#: Points each stroke is resampled to, evenly along its path.
SAMPLES_PER_LINK = 32

#: Bytes of temporaries :func:`contact_table` works in at once (it works in row blocks).
_BLOCK_BYTES = 8 * 1024 * 1024

#: A stroke whose path is at least this many times its box length covers an area.
_AREA_PATH_RATIO = 1.8

#: Contact tables kept, newest last, by a digest of the links they were measured on.
#: Reading one drawing asks for the same table several times (the live reading, then
#: the recognition, each with the drawing turned three ways when it fails), and the
#: table is most of the cost: kept, a pen-up computes 4 tables instead of 9.
#: Each step on it is one dict operation, whole under the GIL, so the kiosk's reading
#: thread and its loop (which drops them) need no lock; oldest first, as inserted.
_KEPT_TABLES = 4
_tables: dict[bytes, Contacts] = {}


@dataclass(frozen=True, eq=False)
class LinkGeometry:
    """Principal axes and oriented bounding box of one stroke.

    ``samples`` is ``(SAMPLES_PER_LINK, 2) float``, the stroke resampled evenly
    along its path; ``centre`` the ``(2,)`` centre of the box; ``axis`` the
    ``(2,)`` unit major axis (sign fixed: pointing to +x, or +y when vertical);
    ``normal`` the unit minor axis; ``half_length`` and ``half_width`` the
    box's half extents along them. ``area_like`` is true for closed loops,
    scribbles and fills, which stand for the area they cover.
    """

    samples: np.ndarray
    centre: np.ndarray
    axis: np.ndarray
    normal: np.ndarray
    half_length: float
    half_width: float
    path_length: float
    area_like: bool

    @property
    def length(self) -> float:
        """Length of the box along the major axis."""
        return 2.0 * self.half_length

    @cached_property
    def ends(self) -> np.ndarray:
        """``(2, 2) float``: the two major-axis endpoints of the box (read-only, computed once)."""
        step = self.axis * self.half_length
        ends = np.array([self.centre - step, self.centre + step])
        ends.setflags(write=False)
        return ends

    @property
    def roundness(self) -> float:
        """Width over length of the box: 0 for a line, 1 for a circle."""
        return self.half_width / self.half_length if self.half_length > 0 else 1.0

    @property
    def degenerate(self) -> bool:
        """True for a dot: a stroke with no extent."""
        return self.half_length <= 1e-9

    def local(self, points: np.ndarray) -> np.ndarray:
        """``(K, 2) float`` coordinates (along the axis, across it) of ``(K, 2)`` points."""
        offset = np.asarray(points, dtype=np.float64) - self.centre
        return np.stack([offset @ self.axis, offset @ self.normal], axis=-1)

    def area_distance(self, points: np.ndarray) -> np.ndarray:
        """``(K,) float`` distance of each point to the ellipse inscribed in the box (0 inside)."""
        halves = np.array([[self.half_length, self.half_width]])
        return _ellipse_distance(self.local(points)[:, None, :], halves)[:, 0]

    def nearest_end(self, point: np.ndarray) -> np.ndarray:
        """``(2,) float``: the major-axis endpoint closest to ``point``."""
        ends = self.ends
        return ends[int(np.argmin(np.linalg.norm(ends - point, axis=1)))]

    def furthest_end(self, point: np.ndarray) -> np.ndarray:
        """``(2,) float``: the major-axis endpoint furthest from ``point``."""
        ends = self.ends
        return ends[int(np.argmax(np.linalg.norm(ends - point, axis=1)))]


def levelled(link: LinkGeometry) -> LinkGeometry:
    """``link`` with a horizontal axis through its box: the axis of a round torso.

    A body drawn as a circle has no principal axis (PCA picks any direction);
    in a side view the body runs left to right, so its axis is taken level.
    """
    xs = link.samples[:, 0]
    low, high = float(xs.min()), float(xs.max())
    centre = np.array([(low + high) / 2.0, float(link.centre[1])])
    return replace(
        link,
        centre=centre,
        axis=np.array([1.0, 0.0]),
        normal=np.array([0.0, 1.0]),
        half_length=(high - low) / 2.0,
        # Narrower than round, so that joints trust the level axis; still as wide as
        # a fat body, so that legs meeting its outline are near it.
        half_width=min(link.half_width, 0.25 * (high - low)),
    )


def aligned(link: LinkGeometry, axis: np.ndarray) -> LinkGeometry:
    """``link`` with its box taken along the unit ``(2,)`` ``axis``: the axis of a round torso.

    A body drawn as a circle has no principal axis of its own; the legs under
    it tell which way it runs (the line through the tops of the upper legs),
    which follows a drawing tilted a few degrees where a level axis would not.
    Width is capped as in :func:`levelled`.
    """
    direction = np.asarray(axis, dtype=np.float64)
    direction = direction / max(float(np.linalg.norm(direction)), 1e-12)
    if direction[0] < 0 or (direction[0] == 0 and direction[1] < 0):
        direction = -direction
    normal = np.array([-direction[1], direction[0]])
    offset = link.samples - link.centre
    along, across = offset @ direction, offset @ normal
    low, high = float(along.min()), float(along.max())
    low_across, high_across = float(across.min()), float(across.max())
    centre = (
        link.centre + (low + high) / 2.0 * direction + (low_across + high_across) / 2.0 * normal
    )
    return replace(
        link,
        centre=centre,
        axis=direction,
        normal=normal,
        half_length=(high - low) / 2.0,
        half_width=min((high_across - low_across) / 2.0, 0.25 * (high - low)),
    )


def resample(points: np.ndarray, count: int = SAMPLES_PER_LINK) -> np.ndarray:
    """``(count, 2) float``: ``(N, 2)`` points evenly spaced along their path."""
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    along = np.concatenate([[0.0], np.cumsum(steps)])
    if along[-1] <= 0.0:
        return np.repeat(points[:1], count, axis=0)
    targets = np.linspace(0.0, along[-1], count)
    return np.stack(
        [np.interp(targets, along, points[:, 0]), np.interp(targets, along, points[:, 1])],
        axis=-1,
    )


def link_geometry(stroke: Stroke) -> LinkGeometry:
    """Principal axes and oriented bounding box of ``stroke`` (any number of points >= 1)."""
    return link_geometries([stroke])[0]


def link_geometries(strokes: Sequence[Stroke]) -> list[LinkGeometry]:
    """:func:`link_geometry` of every stroke, computed together (a drawing in about 0.3 ms)."""
    point_sets = [np.asarray(s.points, dtype=np.float64).reshape(-1, 2) for s in strokes]
    counts = np.array([len(p) for p in point_sets])
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    points = np.concatenate(point_sets)
    steps = np.zeros(len(points))
    steps[1:] = np.linalg.norm(np.diff(points, axis=0), axis=1)
    steps[starts] = 0.0  # no step from one stroke into the next
    travelled = np.cumsum(steps)
    along_path = travelled - np.repeat(travelled[starts], counts)
    paths = along_path[starts + counts - 1]
    # One interpolation for all strokes: each stroke's path moved past the previous one's.
    spacing = float(paths.max()) + 1.0
    offsets = np.arange(len(strokes)) * spacing
    fractions = np.linspace(0.0, 1.0, SAMPLES_PER_LINK)
    targets = (offsets[:, None] + paths[:, None] * fractions[None, :]).ravel()
    path_position = along_path + np.repeat(offsets, counts)
    samples = np.stack(
        [
            np.interp(targets, path_position, points[:, 0]),
            np.interp(targets, path_position, points[:, 1]),
        ],
        axis=-1,
    ).reshape(len(strokes), SAMPLES_PER_LINK, 2)
    mean = samples.mean(axis=1)
    centred = samples - mean[:, None, :]
    covariance = np.einsum("lmi,lmj->lij", centred, centred) / SAMPLES_PER_LINK
    values, vectors = np.linalg.eigh(covariance)
    axes = vectors[:, :, 1].copy()
    # A fixed sign, so reversing a stroke cannot flip its frame.
    flip = (axes[:, 0] < -1e-12) | ((np.abs(axes[:, 0]) <= 1e-12) & (axes[:, 1] < 0))
    axes[flip] *= -1.0
    axes[values[:, 1] <= 1e-18] = (1.0, 0.0)
    normals = np.stack([-axes[:, 1], axes[:, 0]], axis=-1)
    # The box from every drawn point: even resampling can cut a sharp end short.
    offset_points = points - np.repeat(mean, counts, axis=0)
    along = (offset_points * np.repeat(axes, counts, axis=0)).sum(axis=1)
    across = (offset_points * np.repeat(normals, counts, axis=0)).sum(axis=1)
    low = np.stack([np.minimum.reduceat(along, starts), np.minimum.reduceat(across, starts)], -1)
    high = np.stack([np.maximum.reduceat(along, starts), np.maximum.reduceat(across, starts)], -1)
    middle = (low + high) / 2.0
    centres = mean + middle[:, :1] * axes + middle[:, 1:] * normals
    halves = (high - low) / 2.0
    area_like = (halves[:, 0] > 0) & (paths >= _AREA_PATH_RATIO * 2.0 * halves[:, 0])
    return [
        LinkGeometry(
            samples=samples[k],
            centre=centres[k],
            axis=axes[k],
            normal=normals[k],
            half_length=float(halves[k, 0]),
            half_width=float(halves[k, 1]),
            path_length=float(paths[k]),
            area_like=bool(area_like[k]),
        )
        for k in range(len(strokes))
    ]


def _local(points: np.ndarray, centres: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """``(P, L, 2) float``: ``(P, 2)`` points in the frames (along, across) of ``L`` links."""
    dx = points[:, 0:1] - centres[None, :, 0]
    dy = points[:, 1:2] - centres[None, :, 1]
    along = dx * frames[None, :, 0, 0] + dy * frames[None, :, 0, 1]
    across = dx * frames[None, :, 1, 0] + dy * frames[None, :, 1, 1]
    return np.stack([along, across], axis=-1)


def _ellipse_distance(local: np.ndarray, halves: np.ndarray) -> np.ndarray:
    """``(P, L) float``: distance of ``(P, L, 2)`` local points to ``(L, 2)`` ellipses, 0 inside.

    Measured along the ray from the centre, which is exact on the axes and
    close enough elsewhere for telling touching links from distant ones. A
    closed stroke is modelled by the ellipse inscribed in its box rather than
    the box, so that a leg near the end of an oval body is not taken as inside
    the box's empty corner.
    """
    safe = np.maximum(halves, 1e-9)[None, :, :]
    radius = np.sqrt(((local / safe) ** 2).sum(axis=-1))  # 1 on the ellipse
    reach = np.linalg.norm(local, axis=-1)
    return np.where(radius > 1.0, reach * (1.0 - 1.0 / np.maximum(radius, 1e-12)), 0.0)


@dataclass(frozen=True, eq=False)
class Contacts:
    """How every pair of links of a drawing touches.

    ``gap`` is ``(L, L) float``: the distance between links a and b (0 when
    they touch or overlap). ``meeting`` is ``(L, L, 2) float``, the point
    where they come closest (symmetric). ``position`` is ``(L, L) float``:
    where the meeting point of a with b lies along a's major axis, -1 at one
    end, +1 at the other. ``inside`` is ``(L, L) float``, the fraction of a's
    samples inside the ellipse of b's box. ``point_distance`` is ``(L, M, L) float``: the
    distance of sample i of link a to link b. ``end_side`` is ``(L, L) float``:
    -1 when b is at a's first major-axis endpoint (``ends[0]``) and away from
    the second, +1 the other way round, near 0 when both ends are as close.
    """

    gap: np.ndarray
    meeting: np.ndarray
    position: np.ndarray
    inside: np.ndarray
    point_distance: np.ndarray
    end_side: np.ndarray


def contact_table(links: Sequence[LinkGeometry]) -> Contacts:
    """Gaps, meeting points and positions along the axes for every pair of ``links``.

    The same links (the same numbers, not only the same objects) give the same
    table, kept from an earlier call when it is one of the last few; its
    arrays are read-only.
    """
    key = _links_digest(links)
    kept = _tables.get(key)
    if kept is not None:
        return kept
    table = _measure_contacts(links)
    for field in fields(Contacts):
        getattr(table, field.name).setflags(write=False)
    _tables[key] = table
    while len(_tables) > _KEPT_TABLES:
        try:
            del _tables[next(iter(_tables))]
        except (KeyError, StopIteration, RuntimeError):  # another thread got there first
            break
    return table


def forget_contacts() -> None:
    """Drop the kept contact tables: a wiped drawing must not linger in memory either."""
    _tables.clear()


def _links_digest(links: Sequence[LinkGeometry]) -> bytes:
    """A digest of everything :func:`_measure_contacts` reads from ``links``."""
    digest = hashlib.blake2b(digest_size=20)
    digest.update(len(links).to_bytes(8, "little"))
    for link in links:
        for array in (link.samples, link.centre, link.axis, link.normal):
            digest.update(np.ascontiguousarray(array, dtype=np.float64).tobytes())
        digest.update(
            np.array([link.half_length, link.half_width, float(link.area_like)]).tobytes()
        )
    return digest.digest()


def _measure_contacts(links: Sequence[LinkGeometry]) -> Contacts:
    """:func:`contact_table` computed afresh."""
    count = len(links)
    samples = np.stack([link.samples for link in links])  # (L, M, 2)
    per_link = samples.shape[1]
    flat = samples.reshape(-1, 2)
    centres = np.stack([link.centre for link in links])
    frames = np.stack([np.stack([link.axis, link.normal]) for link in links])  # (L, 2, 2)
    halves = np.array([[link.half_length, link.half_width] for link in links])
    ends = np.stack([link.ends for link in links])  # (L, 2, 2)
    # Blocks of links: the sample-to-sample distances of a block are the largest
    # temporary, so memory stays near _BLOCK_BYTES whatever the number of strokes
    # (all of them at once is (L * M)^2 floats: 5 GB for 800 strokes).
    distance = np.empty((count, per_link, count))  # (L, M, L): sample (a, i) to link b
    box = np.empty((count, per_link, count))
    end_points = np.empty((count, 2, count))
    links_per_block = max(1, _BLOCK_BYTES // (8 * per_link * count * per_link * 4))
    for start in range(0, count, links_per_block):
        block = slice(start, min(count, start + links_per_block))
        rows = samples[block].reshape(-1, 2)
        size = len(rows) // per_link
        # The block's links as b: the squares of every sample (a, i) to each of their
        # samples j, ``(size, M_j, L * M_i)``, reduced over j. Over a leading axis numpy
        # takes elementwise minima of whole rows, several times faster than reducing a
        # short last axis, and the minimum (so the table) is exactly the same.
        squared = cdist(rows, flat, "sqeuclidean").reshape(size, per_link, count * per_link)
        nearest = np.minimum.reduce(squared, axis=1)  # (size, L * M)
        del squared
        distance[:, :, block] = np.sqrt(nearest).reshape(size, count, per_link).transpose(1, 2, 0)
        box[block] = _ellipse_distance(_local(rows, centres, frames), halves).reshape(
            size, per_link, count
        )
        end_points[block] = (
            cdist(ends[block].reshape(-1, 2), flat).reshape(size, 2, count, per_link).min(axis=3)
        )
    area = np.array([link.area_like for link in links])
    distance[:, :, area] = np.minimum(distance[:, :, area], box[:, :, area])
    inside = (box <= 1e-9).mean(axis=1)
    one_way = distance.min(axis=1)  # (L, L): a's closest sample to b
    gap = np.minimum(one_way, one_way.T)
    lengths = np.array([link.length for link in links])
    slack = 0.04 * np.minimum(lengths[:, None], lengths[None, :]) + 1e-6
    near = distance <= (gap + slack)[:, None, :]  # (L, M, L)
    # einsum, not matmul: a batched matmul goes to multithreaded BLAS, whose threads cost
    # far more than this small product when the machine is busy (2x the wall clock).
    sums = np.einsum("amb,amd->abd", near.astype(np.float64), samples)  # (L, L, 2)
    counts = near.sum(axis=1).astype(np.float64)
    total = counts + counts.T
    meeting = (sums + sums.transpose(1, 0, 2)) / np.maximum(total, 1.0)[:, :, None]
    along = np.einsum("abk,ak->ab", meeting - centres[:, None, :], frames[:, 0, :])
    position = along / np.maximum(halves[:, :1], 1e-9)
    # Which end of each link is nearer the other link: robust to links that overlap,
    # where the meeting point sits somewhere in the overlap.
    end_area = _ellipse_distance(_local(ends.reshape(-1, 2), centres, frames), halves).reshape(
        count, 2, count
    )
    end_distance = np.where(area[None, None, :], np.minimum(end_points, end_area), end_points)
    first, second = end_distance[:, 0, :], end_distance[:, 1, :]
    end_side = (first - second) / np.maximum(first + second, 1e-9)
    np.fill_diagonal(gap, np.inf)
    return Contacts(
        gap=gap,
        meeting=meeting,
        position=position,
        inside=inside,
        point_distance=distance,
        end_side=end_side,
    )
