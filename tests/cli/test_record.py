"""``motion-doodles record`` as a user runs it on a machine without the device."""

from __future__ import annotations

from pathlib import Path

import pytest

from kiosk.cli import main


def test_a_missing_hid_device_leaves_no_empty_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    output = tmp_path / "r.hid"
    assert main(["record", "--device", "/dev/hidraw-missing", "-o", str(output)]) == 2
    assert not output.exists()
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("motion-doodles record:") and "hidraw-missing" in line


def test_an_existing_file_is_not_removed_when_the_device_is_missing(tmp_path: Path) -> None:
    output = tmp_path / "r.hid"
    output.write_text("# kept\n")
    assert main(["record", "--device", "dead:beef", "-o", str(output)]) == 2
    assert output.exists()


@pytest.mark.parametrize(
    ("device", "name"),
    [
        ("/dev/hidraw0", "r.txt"),
        ("/dev/hidraw0", "r.events"),
        ("/dev/input/event0", "r.hid"),
        ("/dev/input/event0", "r"),
    ],
)
def test_a_file_name_the_readers_would_not_know_is_refused_first(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], device: str, name: str
) -> None:
    output = tmp_path / name
    assert main(["record", "--device", device, "-o", str(output)]) == 2
    assert not output.exists()
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "name the file" in line
