"""The gallery: where it lives, keeping the last N, diagnostics, privacy, reading GIFs back."""

from __future__ import annotations

from pathlib import Path

import pytest

from kiosk.config import GallerySettings
from kiosk.gallery import Gallery, GalleryFrames, data_directory


def frames(count: int = 3, size: tuple[int, int] = (32, 16)) -> GalleryFrames:
    width, height = size
    # A dark block moving across paper: frames share their colours, as kiosk frames do.
    data = []
    for i in range(count):
        row = bytearray(b"\xfa\xf8\xf0" * width)
        for x in range(4 * i, 4 * i + 6):
            row[3 * x : 3 * x + 3] = b"\x1e\x1e\x28"
        data.append(bytes(row) * height)
    return GalleryFrames(size, 10.0, data)


def test_data_directory_order(tmp_path: Path) -> None:
    assert data_directory(GallerySettings(directory=str(tmp_path)), {}) == tmp_path
    state = {"STATE_DIRECTORY": "/var/lib/motion-doodles:/var/lib/other"}
    assert data_directory(GallerySettings(), state) == Path("/var/lib/motion-doodles")
    xdg = {"XDG_DATA_HOME": str(tmp_path)}
    assert data_directory(GallerySettings(), xdg) == tmp_path / "motion-doodles"


def test_keeps_the_last_n_newest_first(tmp_path: Path) -> None:
    gallery = Gallery(tmp_path, keep_last=3)
    saved = []
    for _ in range(5):
        recording = gallery.new_recording()
        assert recording is not None
        recording.write_text('{"header": 1}\n')
        saved.append(gallery.save(frames(), recording))
    entries = gallery.entries()
    assert entries == list(reversed(saved[-3:]))
    assert not any(p.exists() for p in saved[:2])
    assert (entries[0] / "session.jsonl").read_text() == '{"header": 1}\n'
    loaded = gallery.load(entries[0])
    assert loaded is not None and loaded.size == (32, 16) and len(loaded.frames) == 3
    assert loaded.fps == pytest.approx(10.0)


def test_async_save(tmp_path: Path) -> None:
    gallery = Gallery(tmp_path, keep_last=2)
    gallery.save_async(frames(), None)
    gallery.wait()
    assert len(gallery.entries()) == 1 and gallery.version == 1
    gallery.close()


def test_diagnostics_and_crash_leftovers(tmp_path: Path) -> None:
    gallery = Gallery(tmp_path, keep_diagnostics=2)
    recording = gallery.new_recording()
    assert recording is not None
    recording.write_text("{}\n")
    kept = gallery.keep_diagnostic(recording, "boom")
    assert kept is not None and (kept / "session.jsonl").exists()
    assert (kept / "error.txt").read_text() == "boom\n"
    # A recording left in current/ by a crash is moved to diagnostics at the next start.
    leftover = gallery.new_recording()
    assert leftover is not None
    leftover.write_text("{}\n")
    Gallery(tmp_path, keep_diagnostics=2)
    assert not leftover.exists()
    assert len(list((tmp_path / "diagnostics").iterdir())) == 2


def test_privacy_keeps_nothing_and_removes_old_entries(tmp_path: Path) -> None:
    Gallery(tmp_path).save(frames(), None)
    gallery = Gallery(tmp_path, keep_visitor_drawings=False)
    assert gallery.new_recording() is None
    assert gallery.save(frames(), None) is None
    assert gallery.keep_diagnostic(None, "x") is None
    assert gallery.entries() == []
    assert [p for p in tmp_path.rglob("*") if p.is_file()] == []


def test_no_visitor_drawings_means_no_failed_visit_recordings_either(tmp_path: Path) -> None:
    # An earlier run kept a failed visit; the privacy setting removes it and keeps no more.
    before = Gallery(tmp_path, keep_diagnostics=5)
    recording = before.new_recording()
    assert recording is not None
    recording.write_text("{}\n")
    assert before.keep_diagnostic(recording, "boom") is not None
    settings = GallerySettings(directory=str(tmp_path), keep_visitor_drawings=False)
    assert settings.keep_failed_visits == "auto" and not settings.failed_visits_kept
    private = Gallery.from_settings(settings)
    assert private.new_recording() is None
    assert private.keep_diagnostic(None, "crash") is None
    assert not (tmp_path / "diagnostics").exists()
    assert [p for p in tmp_path.rglob("*") if p.is_file()] == []


def test_failed_visits_may_be_kept_without_keeping_drawings(tmp_path: Path) -> None:
    settings = GallerySettings(
        directory=str(tmp_path), keep_visitor_drawings=False, keep_failed_visits=True
    )
    gallery = Gallery.from_settings(settings)
    recording = gallery.new_recording()
    assert recording is not None  # recorded, in case the visit fails
    recording.write_text("{}\n")
    assert gallery.save(frames(), recording) is None  # a finished animation is not kept
    assert not recording.exists() and gallery.entries() == []
    failed = gallery.new_recording()
    assert failed is not None
    failed.write_text("{}\n")
    kept = gallery.keep_diagnostic(failed, "boom")
    assert kept is not None and (kept / "session.jsonl").exists()
    # And the other way round: drawings kept, failed visits not.
    other = tmp_path / "other"
    quiet = Gallery.from_settings(GallerySettings(directory=str(other), keep_failed_visits=False))
    assert quiet.keep_diagnostic(quiet.new_recording(), "boom") is None
    assert not (other / "diagnostics").exists()


def test_unreadable_entry(tmp_path: Path) -> None:
    gallery = Gallery(tmp_path)
    broken = tmp_path / "entries" / "20000101-000000-1-00001"
    broken.mkdir(parents=True)
    (broken / "animation.gif").write_bytes(b"not a gif")
    assert gallery.load(broken) is None
