"""The gallery: where it lives, keeping the last N, diagnostics, privacy, rendering, reading."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
from PIL import Image

from kiosk.config import GallerySettings
from kiosk.doodle.model import Segment
from kiosk.gallery import Gallery, GalleryAnimation, data_directory, frame_size
from tests.characters import make_cat

WALK = GalleryAnimation(make_cat(), [Segment("walk", 0.0, 1.2, 650.0, 1000.0)])


def frames() -> GalleryAnimation:
    """A short walk of the hand-built cat."""
    return WALK


def test_data_directory_order(tmp_path: Path) -> None:
    assert data_directory(GallerySettings(directory=str(tmp_path)), {}) == tmp_path
    state = {"STATE_DIRECTORY": "/var/lib/motion-doodles:/var/lib/other"}
    assert data_directory(GallerySettings(), state) == Path("/var/lib/motion-doodles")
    xdg = {"XDG_DATA_HOME": str(tmp_path)}
    assert data_directory(GallerySettings(), xdg) == tmp_path / "motion-doodles"


def test_keeps_the_last_n_newest_first(tmp_path: Path) -> None:
    gallery = Gallery(tmp_path, keep_last=3, width=480)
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
    assert loaded is not None and loaded.size == (480, 270) and len(loaded.frames) == 31
    assert loaded.fps == pytest.approx(25.0)


def test_async_save(tmp_path: Path) -> None:
    gallery = Gallery(tmp_path, keep_last=2, width=160)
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
    Gallery(tmp_path, width=160).save(frames(), None)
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


@pytest.mark.parametrize("fmt", ["webp", "gif", "apng", "mp4"])
def test_kept_animations_are_drawn_from_the_skeleton_in_the_set_format(
    tmp_path: Path, fmt: str
) -> None:
    gallery = Gallery(tmp_path, fmt=fmt, width=320, fps=20.0)
    entry = gallery.save(WALK, None)
    assert entry is not None
    path = gallery.animation_file(entry)
    assert path is not None and path.name == f"animation.{fmt}"
    # 1.2 s at 20 fps: the animation's 25 frames (its last pose included), full size.
    if fmt == "mp4":
        with av.open(str(path)) as container:
            decoded = [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]
        first, last = decoded[0], decoded[-1]
        assert len(decoded) == 25 and first.shape == (180, 320, 3)
    else:
        with Image.open(path) as image:
            assert image.size == (320, 180) and image.n_frames == 25
            first = np.asarray(image.convert("RGB"))
            image.seek(24)
            last = np.asarray(image.convert("RGB"))
    # Ink, drawn from the skeleton: the cat walked to the right.
    ink = [np.argwhere(frame.min(axis=2) < 100)[:, 1].mean() for frame in (first, last)]
    assert ink[1] - ink[0] > 40
    loaded = gallery.load(entry)
    assert loaded is not None and len(loaded.frames) == 25 and loaded.fps == pytest.approx(20.0)


def test_the_kiosk_draws_in_a_worker_process(tmp_path: Path) -> None:
    settings = GallerySettings(directory=str(tmp_path), gif_width=160, format="gif")
    gallery = Gallery.from_settings(settings)
    assert gallery.processes
    gallery.save_async(WALK, None)
    gallery.wait()
    gallery.close()
    [entry] = gallery.entries()
    assert (entry / "animation.gif").is_file()


def test_frame_sizes_are_even_and_wide() -> None:
    assert frame_size(960) == (960, 540)
    assert frame_size(481) == (480, 270)
    assert frame_size(250) == (250, 140)
