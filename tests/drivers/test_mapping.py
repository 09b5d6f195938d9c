"""Tests for drivers.mapping: pressure curve, letterboxed surface mapping, rotation."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.mapping import ROTATIONS, PressureCurve, SurfaceMapping, mapping_factory
from drivers.raw import AxisRanges, RawPenFrame

WIDE = AxisRanges(x_min=0, x_max=32000, y_min=0, y_max=18000, pressure_max=2047)


@st.composite
def mappings(draw: st.DrawFn) -> SurfaceMapping:
    x_min = draw(st.integers(-1000, 1000))
    y_min = draw(st.integers(-1000, 1000))
    ranges = AxisRanges(
        x_min=x_min,
        x_max=x_min + draw(st.integers(100, 60000)),
        y_min=y_min,
        y_max=y_min + draw(st.integers(100, 60000)),
        pressure_max=draw(st.integers(0, 8191)),
        width_mm=draw(st.one_of(st.none(), st.floats(20.0, 500.0))),
        height_mm=draw(st.one_of(st.none(), st.floats(20.0, 500.0))),
    )
    left = draw(st.floats(0.0, 0.45))
    top = draw(st.floats(0.0, 0.45))
    right = draw(st.floats(left + 0.05, 1.0))
    bottom = draw(st.floats(top + 0.05, 1.0))
    surface = (draw(st.integers(320, 4000)), draw(st.integers(240, 3000)))
    return SurfaceMapping(
        ranges,
        surface,
        area=(left, top, right, bottom),
        rotation=draw(st.sampled_from(ROTATIONS)),
        keep_aspect=draw(st.booleans()),
    )


def area_corners(mapping: SurfaceMapping) -> list[tuple[float, float]]:
    ranges = mapping.ranges
    left, top, right, bottom = mapping.area
    xs = [ranges.x_min + f * (ranges.x_max - ranges.x_min) for f in (left, right)]
    ys = [ranges.y_min + f * (ranges.y_max - ranges.y_min) for f in (top, bottom)]
    return [(x, y) for x in xs for y in ys]


@settings(max_examples=150, deadline=None)
@given(mappings())
def test_area_corners_land_on_letterbox_corners(mapping: SurfaceMapping) -> None:
    box_left, box_top, box_width, box_height = mapping.letterbox
    expected = {
        (round(box_left + dx * box_width, 6), round(box_top + dy * box_height, 6))
        for dx in (0, 1)
        for dy in (0, 1)
    }
    got = {tuple(round(c, 6) for c in mapping.map(x, y)) for x, y in area_corners(mapping)}
    assert got == expected


@settings(max_examples=150, deadline=None)
@given(mappings())
def test_letterbox_is_centred_and_inside_surface(mapping: SurfaceMapping) -> None:
    width, height = mapping.surface
    box_left, box_top, box_width, box_height = mapping.letterbox
    assert box_left >= -1e-9 and box_top >= -1e-9
    assert box_left + box_width <= width + 1e-6 and box_top + box_height <= height + 1e-6
    assert math.isclose(box_left, width - box_left - box_width, abs_tol=1e-6)
    assert math.isclose(box_top, height - box_top - box_height, abs_tol=1e-6)
    # Letterboxing fills one dimension completely.
    assert math.isclose(box_width, width) or math.isclose(box_height, height)


@settings(max_examples=150, deadline=None)
@given(mappings())
def test_aspect_ratio_is_kept(mapping: SurfaceMapping) -> None:
    ranges = mapping.ranges
    left, top, right, bottom = mapping.area
    if ranges.width_mm and ranges.height_mm:
        physical = ((right - left) * ranges.width_mm, (bottom - top) * ranges.height_mm)
    else:
        physical = (
            (right - left) * (ranges.x_max - ranges.x_min),
            (bottom - top) * (ranges.y_max - ranges.y_min),
        )
    if mapping.rotation in (90, 270):
        physical = (physical[1], physical[0])
    _, _, box_width, box_height = mapping.letterbox
    if mapping.keep_aspect:
        assert math.isclose(box_width / box_height, physical[0] / physical[1], rel_tol=1e-9)
    else:
        assert (box_width, box_height) == mapping.surface


@settings(max_examples=150, deadline=None)
@given(mappings(), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_inverse_round_trips(mapping: SurfaceMapping, fx: float, fy: float) -> None:
    ranges = mapping.ranges
    x = ranges.x_min + fx * (ranges.x_max - ranges.x_min) * 1.2 - 0.1 * ranges.x_max
    y = ranges.y_min + fy * (ranges.y_max - ranges.y_min) * 1.2 - 0.1 * ranges.y_max
    back = mapping.unmap(*mapping.map(x, y, clamp=False))
    assert back[0] == pytest.approx(x, abs=1e-6 * (ranges.x_max - ranges.x_min))
    assert back[1] == pytest.approx(y, abs=1e-6 * (ranges.y_max - ranges.y_min))


@settings(max_examples=100, deadline=None)
@given(mappings(), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_rotation_by_180_twice_is_identity(mapping: SurfaceMapping, fx: float, fy: float) -> None:
    """Turning a 180-degree mapping's output back through 180 gives the unrotated point."""
    plain = SurfaceMapping(
        mapping.ranges, mapping.surface, mapping.area, rotation=0, keep_aspect=mapping.keep_aspect
    )
    turned = SurfaceMapping(
        mapping.ranges, mapping.surface, mapping.area, rotation=180, keep_aspect=mapping.keep_aspect
    )
    ranges = mapping.ranges
    x = ranges.x_min + fx * (ranges.x_max - ranges.x_min)
    y = ranges.y_min + fy * (ranges.y_max - ranges.y_min)
    # Rotate once: the point seen by a tablet turned 180 degrees ...
    px, py = turned.map(x, y, clamp=False)
    # ... rotate again: read that pixel back through the unturned mapping and turn it.
    x_once, y_once = plain.unmap(px, py)
    twice = turned.map(x_once, y_once, clamp=False)
    assert twice[0] == pytest.approx(plain.map(x, y, clamp=False)[0], abs=1e-6)
    assert twice[1] == pytest.approx(plain.map(x, y, clamp=False)[1], abs=1e-6)
    assert turned.rotate_tilt(*turned.rotate_tilt(10.0, -20.0)) == (10.0, -20.0)


def test_rotation_moves_the_top_left_corner() -> None:
    surface = (1600, 900)
    expected = {
        0: (0.0, 0.0),
        90: (1600.0, 0.0),  # turned clockwise: the device's origin is now at the top right
        180: (1600.0, 900.0),
        270: (0.0, 900.0),
    }
    for rotation, corner in expected.items():
        mapping = SurfaceMapping(WIDE, surface, rotation=rotation, keep_aspect=False)
        assert mapping.map(0, 0) == pytest.approx(corner)


def test_letterbox_of_a_wide_tablet_on_a_4_3_surface() -> None:
    # 32000 x 18000 is 16:9; on 1600 x 1200 it fills the width, bars above and below.
    mapping = SurfaceMapping(WIDE, (1600, 1200))
    assert mapping.letterbox == pytest.approx((0.0, 150.0, 1600.0, 900.0))
    assert mapping.map(16000, 9000) == pytest.approx((800.0, 600.0))
    # Outside the area is clamped to the letterbox edge.
    assert mapping.map(-500, 40000) == pytest.approx((0.0, 1050.0))


def test_millimetres_decide_the_aspect_ratio() -> None:
    # Square in device units, but 200 x 100 mm: the mapping must be 2:1.
    ranges = AxisRanges(0, 1000, 0, 1000, 1023, width_mm=200.0, height_mm=100.0)
    mapping = SurfaceMapping(ranges, (1000, 1000))
    assert mapping.letterbox == pytest.approx((0.0, 250.0, 1000.0, 500.0))


def test_area_selects_part_of_the_tablet() -> None:
    mapping = SurfaceMapping(WIDE, (1600, 900), area=(0.5, 0.5, 1.0, 1.0))
    assert mapping.map(16000, 9000) == pytest.approx((0.0, 0.0))
    assert mapping.map(32000, 18000) == pytest.approx((1600.0, 900.0))
    assert mapping.map(0, 0) == pytest.approx((0.0, 0.0))  # clamped


@pytest.mark.parametrize(
    "arguments",
    [
        {"area": (0.5, 0.0, 0.4, 1.0)},
        {"area": (0.0, 0.0, 1.0)},
        {"area": (-0.1, 0.0, 1.0, 1.0)},
        {"rotation": 45},
        {"surface": (0, 100)},
    ],
)
def test_invalid_mappings_are_refused(arguments: dict[str, object]) -> None:
    values: dict[str, object] = {"surface": (100, 100), **arguments}
    with pytest.raises(ValueError):
        SurfaceMapping(WIDE, **values)  # type: ignore[arg-type]


def test_empty_ranges_are_refused() -> None:
    with pytest.raises(ValueError, match="empty"):
        SurfaceMapping(AxisRanges(0, 0, 0, 100, 0), (100, 100))


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 4095), st.floats(0.1, 10.0), st.floats(0.0, 1.0))
def test_pressure_curve_stays_in_range_and_is_monotonic(
    raw: int, gamma: float, threshold: float
) -> None:
    curve = PressureCurve(gamma=gamma, tip_threshold=threshold)
    value = curve.pressure(raw, 4095)
    assert 0.0 <= value <= 1.0
    assert curve.pressure(min(raw + 1, 4095), 4095) >= value
    assert curve.tip_down(raw, 4095) == (raw / 4095 > threshold)


def test_pressure_curve_values() -> None:
    curve = PressureCurve(gamma=2.0, tip_threshold=0.1)
    assert curve.pressure(512, 1024) == pytest.approx(0.25)
    assert curve.pressure(5000, 1024) == 1.0
    assert curve.pressure(-3, 1024) == 0.0
    assert not curve.tip_down(100, 1024)
    assert curve.tip_down(200, 1024)
    with pytest.raises(ValueError):
        PressureCurve(gamma=0.0)
    with pytest.raises(ValueError):
        PressureCurve(tip_threshold=1.5)


def test_to_sample_applies_curve_threshold_and_rotation() -> None:
    mapping = SurfaceMapping(
        WIDE, (1600, 900), rotation=180, pressure=PressureCurve(gamma=2.0, tip_threshold=0.05)
    )
    frame = RawPenFrame(
        time=1.5,
        x=0,
        y=0,
        pressure=1023,
        tip_down=True,
        in_range=True,
        tilt_x=10.0,
        tilt_y=5.0,
        buttons=1,
    )
    sample = mapping.to_sample(frame, "isdv4")
    assert (sample.x, sample.y) == pytest.approx((1600.0, 900.0))
    assert sample.pressure == pytest.approx((1023 / 2047) ** 2)
    assert sample.tip_down and sample.in_range
    assert (sample.tilt_x, sample.tilt_y) == (-10.0, -5.0)
    assert sample.buttons == 1 and sample.source == "isdv4" and sample.time == 1.5

    light = mapping.to_sample(
        RawPenFrame(time=2.0, x=0, y=0, pressure=50, tip_down=True, in_range=True), "isdv4"
    )
    assert not light.tip_down and light.pressure == 0.0


def test_to_sample_without_pressure_axis_uses_the_tip_switch() -> None:
    ranges = AxisRanges(0, 100, 0, 100, 0)
    mapping = SurfaceMapping(ranges, (100, 100))
    down = mapping.to_sample(RawPenFrame(0.0, 50, 50, 0, True, True), "x")
    up = mapping.to_sample(RawPenFrame(0.0, 50, 50, 0, False, True), "x")
    assert down.tip_down and down.pressure == 1.0
    assert not up.tip_down and up.pressure == 0.0


def test_mapping_factory_builds_per_device_and_checks_early() -> None:
    build = mapping_factory((800, 600), area=(0.0, 0.0, 0.5, 1.0), rotation=180, pressure_gamma=2.0)
    mapping = build(WIDE)
    assert mapping.rotation == 180 and mapping.area == (0.0, 0.0, 0.5, 1.0)
    assert mapping.pressure.gamma == 2.0
    with pytest.raises(ValueError):
        mapping_factory((800, 600), rotation=45)


@settings(max_examples=150, deadline=None)
@given(mappings(), st.floats(-1e6, 1e6), st.floats(-1e6, 1e6))
def test_every_point_lands_inside_the_letterbox(
    mapping: SurfaceMapping, x: float, y: float
) -> None:
    px, py = mapping.map(x, y)
    box_left, box_top, box_width, box_height = mapping.letterbox
    assert box_left - 1e-6 <= px <= box_left + box_width + 1e-6
    assert box_top - 1e-6 <= py <= box_top + box_height + 1e-6
