"""Fixtures for the HID tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from drivers.hidrecorder import parse_hid_recording


@pytest.fixture(scope="session")
def ntrig_pen_reports(device_data: Path) -> tuple[bytes, list[bytes]]:
    """The N-trig recording's descriptor and its pen reports (report id 1)."""
    with (device_data / "hid" / "n-trig_1b96_1000.hid").open() as handle:
        (interface,) = parse_hid_recording(handle)
    return interface.descriptor, [report for _, report in interface.reports if report[0] == 1]
