"""The encoders: each format read back by Pillow or PyAV, timing, transparency, safe writes."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from kiosk.errors import UnusableInput
from kiosk.export import (
    FrameSource,
    format_for,
    frame_durations_ms,
    write_animation,
    write_png,
)

SIZE = (64, 48)


def moving_square(count: int, fps: float, transparent: bool = False) -> FrameSource:
    """A red square crossing the picture: frame ``i`` has it at ``x = 2 i``."""

    def frame(index: int) -> Image.Image:
        pixels = np.zeros((SIZE[1], SIZE[0], 4), np.uint8)
        if not transparent:
            pixels[:] = (250, 248, 240, 255)
        pixels[16:32, 2 * index : 2 * index + 12] = (200, 30, 30, 255)
        image = Image.fromarray(pixels, mode="RGBA")
        return image if transparent else image.convert("RGB")

    return FrameSource(count, SIZE, fps, frame)


def pillow_frames(path: Path) -> tuple[str, int, int, list[Image.Image]]:
    """(format, frames, total milliseconds, every frame as RGBA) as Pillow reads ``path``."""
    with Image.open(path) as image:
        frames, total = [], 0
        for index in range(image.n_frames):
            image.seek(index)
            image.load()
            total += int(image.info["duration"])
            frames.append(image.convert("RGBA"))
        return str(image.format), image.n_frames, total, frames


@pytest.mark.parametrize(("fmt", "kind"), [("gif", "GIF"), ("webp", "WEBP"), ("apng", "PNG")])
@pytest.mark.parametrize("transparent", [False, True])
def test_pillow_reads_back_every_frame_at_the_right_time(
    tmp_path: Path, fmt: str, kind: str, transparent: bool
) -> None:
    path = tmp_path / f"square.{fmt}"
    assert write_animation(path, moving_square(20, 25.0, transparent)) == 20
    read, count, total, frames = pillow_frames(path)
    assert (read, count, total) == (kind, 20, 800)
    for index in (0, 7, 19):
        pixels = np.asarray(frames[index])
        centre = pixels[24, 2 * index + 6]
        assert centre[0] > 150 and centre[1] < 90 and centre[3] == 255  # the square, moved
        corner = pixels[2, 62]
        assert corner[3] == (0 if transparent else 255)
        if not transparent:
            assert abs(int(corner[0]) - 250) < 8


def test_mp4_is_h264_with_every_frame_and_the_duration(tmp_path: Path) -> None:
    path = tmp_path / "square.mp4"
    write_animation(path, moving_square(24, 12.0))
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        assert stream.codec_context.name == "h264"
        assert (stream.width, stream.height) == SIZE
        decoded = [frame.to_ndarray(format="rgb24") for frame in container.decode(stream)]
        assert stream.duration is not None
        assert float(stream.duration * stream.time_base) == pytest.approx(2.0)
    assert len(decoded) == 24
    # Lossy but faithful: the square is where it was drawn, in every frame.
    for index in (0, 11, 23):
        assert decoded[index][24, 2 * index + 6, 0] > 150
        assert decoded[index][24, 2 * index + 6, 1] < 90


def test_frames_folder_and_png_still(tmp_path: Path) -> None:
    folder = tmp_path / "frames"
    write_animation(folder, moving_square(5, 10.0))
    assert sorted(p.name for p in folder.iterdir()) == [f"frame_{i:05d}.png" for i in range(5)]
    still = tmp_path / "still.png"
    write_png(still, moving_square(5, 10.0, transparent=True).frame(3))
    with Image.open(still) as image:
        assert image.mode == "RGBA" and image.getpixel((0, 0))[3] == 0  # type: ignore[index]


@given(st.integers(1, 400), st.sampled_from([10.0, 12.5, 24.0, 25.0, 29.97, 30.0, 50.0, 60.0]))
def test_frame_times_add_up_to_the_length(count: int, fps: float) -> None:
    for grid in (1, 10):
        durations = frame_durations_ms(count, fps, grid)
        assert len(durations) == count
        assert all(d >= grid and d % grid == 0 for d in durations)
        assert abs(sum(durations) - count * 1000.0 / fps) <= grid / 2 + 1e-9


def test_formats_from_suffixes_and_names(tmp_path: Path) -> None:
    assert format_for(tmp_path / "a.MP4") == "mp4"
    assert format_for(tmp_path / "a.apng") == "apng"
    assert format_for(tmp_path / "frames") == "frames"
    assert format_for(tmp_path / "a.gif", "webp") == "webp"
    with pytest.raises(UnusableInput, match="unknown format"):
        format_for(tmp_path / "a.avi")
    with pytest.raises(UnusableInput, match="unknown format"):
        format_for(tmp_path / "a.gif", "flv")


def test_refusals(tmp_path: Path) -> None:
    with pytest.raises(UnusableInput, match="at most 50 fps"):
        write_animation(tmp_path / "fast.gif", moving_square(3, 60.0))
    odd = FrameSource(3, (63, 48), 10.0, lambda i: Image.new("RGB", (63, 48)))
    with pytest.raises(UnusableInput, match="even width"):
        write_animation(tmp_path / "odd.mp4", odd)
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(UnusableInput, match="not a folder"):
        write_animation(blocker / "out.gif", moving_square(3, 10.0))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


@pytest.mark.parametrize("fmt", ["gif", "webp", "apng", "mp4"])
def test_a_failed_write_leaves_the_old_file_and_no_half_written_one(
    tmp_path: Path, fmt: str
) -> None:
    path = tmp_path / f"kept.{fmt}"
    path.write_bytes(b"the earlier file")
    good = moving_square(10, 10.0)

    def failing(index: int) -> Image.Image:
        if index == 6:
            raise RuntimeError("the renderer broke")
        return good.frame(index)

    with pytest.raises(RuntimeError):
        write_animation(path, FrameSource(10, SIZE, 10.0, failing))
    assert path.read_bytes() == b"the earlier file"
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


@pytest.mark.parametrize(
    ("fmt", "transparent"),
    [(f, t) for f in ("gif", "webp", "apng") for t in (False, True)] + [("mp4", False)],
)
def test_a_still_moment_keeps_every_frame_and_its_length(
    tmp_path: Path, fmt: str, transparent: bool
) -> None:
    """Identical frames (the animal standing still) stay frames of their own, each shown
    for its time and looking as drawn: readers count every frame drawn."""
    moving = moving_square(30, 10.0, transparent)

    def frame(index: int) -> Image.Image:  # moves, holds still from 8 to 21, moves on
        return moving.frame(index if index < 8 else max(8, index - 14))

    path = tmp_path / f"held.{fmt}"
    assert write_animation(path, FrameSource(30, SIZE, 10.0, frame)) == 30
    if fmt == "mp4":
        with av.open(str(path)) as container:
            stream = container.streams.video[0]
            assert sum(1 for _ in container.decode(stream)) == 30
            assert stream.duration is not None
            assert float(stream.duration * stream.time_base) == pytest.approx(3.0)
        return
    _, count, total, frames = pillow_frames(path)
    assert (count, total) == (30, 3000)
    for index in range(30):
        shown = np.asarray(frames[index]).astype(int)
        drawn = np.asarray(frame(index).convert("RGBA")).astype(int)
        if transparent:  # where it is see-through, its colour does not show
            shown[shown[..., 3] == 0] = 0
            drawn[drawn[..., 3] == 0] = 0
        error = np.abs(shown - drawn)
        # GIF and APNG: exact but for one pixel (by the least step); WebP is lossy.
        assert error.mean() < (2.0 if fmt == "webp" else 0.01), index
        assert error.max() <= (80 if fmt == "webp" else 12), index
