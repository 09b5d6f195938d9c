"""Decode every hid-recorder file of a folder as a new user would, and count the strokes.

What it is for: measuring the HID layer on a collection of real recordings
(the public HID device database's ``events/tablet`` and ``events/pen_touch``
folders, or a museum's own captures) without keeping them in the repository.
For each ``*.hid`` it prints the decoded frames and pen-down strokes, or the
one-line reason ``convert`` would give; the last line counts the files that
decoded into at least one stroke.

Run: ``PYTHONPATH=. python tools/decode_recordings.py FOLDER``
"""

from __future__ import annotations

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from drivers.hidrecorder import HidRecordingError, read_hid_recording  # noqa: E402


def strokes(tips: list[bool]) -> int:
    """Pen-down runs: how many times the tip went down."""
    return sum(1 for before, now in zip([False, *tips], tips, strict=False) if now and not before)


def main(argv: list[str]) -> int:
    if len(argv) != 1 or not Path(argv[0]).is_dir():
        print("usage: decode_recordings.py FOLDER", file=sys.stderr)
        return 2
    paths = sorted(Path(argv[0]).glob("*.hid"))
    decoded = 0
    for path in paths:
        try:
            recording = read_hid_recording(path)
        except HidRecordingError as error:
            print(f"no pen   {path.name}: {str(error).split(': ', 1)[-1]}")
            continue
        count = strokes([frame.tip_down for frame in recording.frames])
        decoded += count > 0
        label = "strokes" if count else "no pen  "
        print(f"{label}  {path.name}: {len(recording.frames)} frames, {count} strokes")
    print(f"{decoded} of {len(paths)} recordings decode into strokes")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
