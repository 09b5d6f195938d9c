"""Encoding rendered animations to files: GIF, animated WebP, APNG, MP4 (H.264) and PNG.

Frames come from a :class:`FrameSource` (how many, their size, the frame
rate and a function giving frame ``i`` as a Pillow image, RGB or RGBA), so a
long animation is drawn one frame at a time as the encoder wants it and
nothing here knows how frames are drawn. :func:`write_animation` writes one
file in a format from :data:`FORMATS`:

``gif``
    Looping GIF, one palette for the whole animation. With RGBA frames the
    background is transparent (one palette entry; a pixel is transparent
    where it is less than half covered). Frame times are whole centiseconds
    and viewers stretch anything under 20 ms, so GIF takes at most 50 fps;
    each frame time is rounded so the total stays the animation's length.
``webp``, ``apng``
    Looping animated WebP (lossy, alpha kept) and APNG (lossless), both
    with Pillow; millisecond frame times, rounded the same way.

Every frame stays a frame of its own in the file, so a reader counts as
many frames as were drawn, each with its own time, even where the animal
holds still. Pillow (GIF, APNG) and libwebp fold a frame that is the same
as the one before (for lossy WebP: within its tolerance) into a longer one,
and no option turns that off, so such a frame is kept apart by one pixel:
in a GIF it takes a twin palette entry of the same colour (invisible); in
an APNG and a WebP its alpha changes by 1/255 (transparent frames) or its
red by the least that counts (opaque ones: one level in an APNG, just over
the encoder's tolerance, a few levels, in a lossy WebP). The kept-apart
frame costs a few bytes: its change is one pixel.
``mp4``
    H.264 (``yuv420p``, so width and height must be even) in an MP4
    container, with PyAV, whose wheels carry FFmpeg and libx264: nothing to
    install by hand. No transparency.

Every file is written under a temporary name beside the final one and moved
into place with :func:`os.replace`, so a failed or interrupted write never
leaves a half-written file under the final name. Problems a caller can fix
(format unknown, GIF too fast, odd MP4 size, folder not writable) raise
:class:`~kiosk.errors.UnusableInput` with one line.

Not part of the pure core: this module writes files (Pillow, PyAV).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np
from PIL import Image

from kiosk.errors import UnusableInput

__all__ = [
    "ANIMATED",
    "FORMATS",
    "FrameSource",
    "check_writable",
    "format_for",
    "frame_durations_ms",
    "shared_palette",
    "suffix_of",
    "write_animation",
    "write_atomically",
    "write_png",
]

#: Animated formats and the file suffix each is written with.
ANIMATED: dict[str, str] = {"gif": ".gif", "webp": ".webp", "apng": ".apng", "mp4": ".mp4"}
#: Every format :func:`format_for` names: the animated ones, a PNG still, a folder of PNGs.
FORMATS: tuple[str, ...] = (*ANIMATED, "png", "frames")
#: GIF frame times are whole centiseconds; viewers stretch those under 20 ms.
GIF_MAX_FPS = 50.0
#: Colours in a GIF's palette (one more is kept for transparency).
GIF_COLOURS = 255
#: The GIF palette entry that repeats a colour of the animation (keeps a still frame apart).
GIF_TWIN = GIF_COLOURS - 1
#: Lossy WebP quality.
WEBP_QUALITY = 90

Progress = Callable[[int, int], None]

# Read once (setting it is the only way to read it, and is not thread-safe).
_UMASK = os.umask(0o022)
os.umask(_UMASK)


@dataclass(frozen=True)
class FrameSource:
    """An animation's frames, drawn on demand.

    ``frame(i)`` for ``0 <= i < count`` is a Pillow image of ``size``
    (width, height), mode ``RGB``, or ``RGBA`` for a transparent background.
    """

    count: int
    size: tuple[int, int]
    fps: float
    frame: Callable[[int], Image.Image]

    @property
    def duration(self) -> float:
        """Seconds the animation plays: one frame time per frame."""
        return self.count / self.fps


def suffix_of(fmt: str) -> str:
    """The file suffix ``fmt`` is written with (``""`` for a folder of frames)."""
    if fmt == "png":
        return ".png"
    return ANIMATED.get(fmt, "")


def format_for(path: Path, fmt: str | None = None) -> str:
    """The format to write ``path`` in: ``fmt`` if given, else from the suffix.

    No suffix (or an existing folder) means a folder of PNG frames; a suffix
    that names no format is an :class:`UnusableInput`.
    """
    if fmt is not None:
        fmt = fmt.lower()
        if fmt not in FORMATS:
            raise UnusableInput(f"unknown format {fmt!r} (one of {', '.join(FORMATS)})")
        return fmt
    suffix = path.suffix.lower()
    if not suffix or path.is_dir():
        return "frames"
    for name in FORMATS:
        if suffix_of(name) == suffix:
            return name
    raise UnusableInput(
        f"{path}: unknown format {suffix!r} "
        f"(.gif, .webp, .apng, .mp4, .png, or a folder for PNG frames)"
    )


def check_writable(folder: Path) -> None:
    """Raise :class:`UnusableInput` unless files can be created in ``folder`` (made if missing)."""
    if folder.exists() and not folder.is_dir():
        raise UnusableInput(f"{folder}: not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        reason = error.strerror or error
        raise UnusableInput(f"{folder}: cannot make the folder: {reason}") from None
    if not folder.is_dir() or not os.access(folder, os.W_OK | os.X_OK):
        raise UnusableInput(f"{folder}: the folder cannot be written")


@contextlib.contextmanager
def write_atomically(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path``; moved onto ``path`` only if the block succeeds.

    The temporary name keeps the suffix, so encoders that pick a container
    from it still can. On any error it is deleted and ``path`` is untouched.
    """
    check_writable(path.parent)
    handle, name = tempfile.mkstemp(prefix=f".{path.stem}-", suffix=path.suffix, dir=path.parent)
    os.close(handle)
    temporary = Path(name)
    try:
        yield temporary
        os.chmod(temporary, 0o666 & ~_UMASK)  # mkstemp makes it private; a saved file is not
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def frame_durations_ms(count: int, fps: float, grid_ms: int = 1) -> list[int]:
    """Each frame's time on a ``grid_ms`` grid, so frame ``i`` starts at ``i / fps`` rounded.

    The times add up to ``count / fps`` (to the grid), whatever the rate:
    at 30 fps on GIF's 10 ms grid they go 30, 40, 30, ...
    """
    if not (fps > 0 and np.isfinite(fps)):
        raise UnusableInput(f"frames per second must be positive, got {fps}")
    starts = np.rint(np.arange(count + 1) * (1000.0 / fps) / grid_ms).astype(np.int64) * grid_ms
    return [int(d) for d in np.maximum(np.diff(starts), grid_ms)]


def shared_palette(images: Sequence[Image.Image], colours: int = GIF_COLOURS) -> Image.Image:
    """One palette image for the whole animation, so colours do not flicker between frames.

    Built from ``images`` (a few frames spread over the animation) stacked
    into one sheet, so a colour that shows only in some frames is kept.
    """
    chosen = [image.convert("RGB") for image in images]
    width = max(image.width for image in chosen)
    sheet = Image.new("RGB", (width, sum(image.height for image in chosen)))
    y = 0
    for image in chosen:
        sheet.paste(image, (0, y))
        y += image.height
    return sheet.quantize(colors=colours)


def _samples(source: FrameSource, count: int = 8) -> list[int]:
    return sorted({round(i) for i in np.linspace(0, source.count - 1, min(count, source.count))})


def _flatten(image: Image.Image, matte: tuple[int, int, int] = (255, 255, 255)) -> Image.Image:
    """An RGB copy of ``image``, a transparent one laid on ``matte``."""
    if image.mode != "RGBA":
        return image.convert("RGB")
    flat = Image.new("RGB", image.size, matte)
    flat.paste(image, mask=image.getchannel("A"))
    return flat


def _frames(source: FrameSource, progress: Progress | None) -> Iterator[Image.Image]:
    for index in range(source.count):
        image = source.frame(index)
        if image.size != source.size:
            raise ValueError(f"frame {index} is {image.size}, not {source.size}")
        if progress is not None:
            progress(index + 1, source.count)
        yield image


def _write_gif(path: Path, source: FrameSource, progress: Progress | None) -> None:
    if source.fps > GIF_MAX_FPS + 1e-9:
        raise UnusableInput(f"GIF plays at most {GIF_MAX_FPS:g} fps, not {source.fps:g}")
    first = source.frame(0)
    transparent = first.mode == "RGBA"
    samples = [first if i == 0 else source.frame(i) for i in _samples(source)]
    # One entry fewer than GIF allows: the last but one repeats the commonest colour
    # drawn (the paper, or with transparency the commonest ink), to keep a still frame
    # apart from the one before it without a visible change.
    palette = shared_palette([_flatten(image) for image in samples], GIF_COLOURS - 1)
    counts = np.zeros(256, np.int64)
    for image in samples:
        indices = np.asarray(_flatten(image).quantize(palette=palette, dither=Image.Dither.NONE))
        if transparent:
            indices = indices[np.asarray(image.getchannel("A")) >= 128]
        counts += np.bincount(indices.ravel(), minlength=256)[:256]
    common = int(np.argmax(counts[:GIF_TWIN]))
    colours = (palette.getpalette() or [])[: 3 * GIF_TWIN]
    colours += [0] * (3 * GIF_TWIN - len(colours))
    colours += [*colours[3 * common : 3 * common + 3], 0, 0, 0]
    previous: list[np.ndarray] = []

    def paletted(image: Image.Image) -> Image.Image:
        pixels = np.asarray(_flatten(image).quantize(palette=palette, dither=Image.Dither.NONE))
        pixels = pixels.copy()
        if transparent:
            pixels[np.asarray(image.getchannel("A")) < 128] = GIF_COLOURS
        if previous and np.array_equal(pixels, previous[0]):
            _keep_gif_frame_apart(pixels, common, colours)
        previous[:] = [pixels]
        indexed = Image.fromarray(pixels, mode="P")
        indexed.putpalette(colours)
        return indexed

    frames = (paletted(image) for image in _frames(source, progress))
    head = next(frames)
    options: dict[str, object] = (
        {"disposal": 2, "transparency": GIF_COLOURS} if transparent else {"disposal": 1}
    )
    head.save(
        path,
        format="GIF",
        save_all=True,
        append_images=frames,
        duration=frame_durations_ms(source.count, source.fps, grid_ms=10),
        loop=0,
        optimize=False,
        **options,
    )


def _keep_gif_frame_apart(pixels: np.ndarray, common: int, colours: list[int]) -> None:
    """Change ``(H, W) uint8`` palette indices, the same as the frame before's, so they are not,
    invisibly: one pixel of the common colour takes its twin entry (same colour).

    With no pixel of that colour, the first pixel takes the nearest other colour instead
    (a change of one pixel by the least the palette allows).
    """
    flat = pixels.reshape(-1)
    found = np.flatnonzero(flat == common)
    if len(found):
        flat[found[0]] = GIF_TWIN
        return
    table = np.array(colours, dtype=np.int64).reshape(-1, 3)[:GIF_COLOURS]
    index = int(flat[0])
    if index >= len(table):  # a transparent pixel: any opaque change is visible; the least
        flat[0] = common
        return
    distance = np.abs(table - table[index]).sum(axis=1)
    distance[index] = np.iinfo(np.int64).max
    flat[0] = int(np.argmin(distance))


def _webp_tolerance(quality: int) -> int:
    """The channel difference up to which libwebp's animation encoder, when lossy, takes
    two pixels of the same alpha as the same (``QualityToMaxDiff`` in ``anim_encode.c``)."""
    root = (quality / 100.0) ** 0.5
    return int(31.0 * (1.0 - root) + root + 0.5)


def _apart(
    images: Iterable[Image.Image],
    same: Callable[[np.ndarray, np.ndarray], bool],
    step: int,
    previous: np.ndarray | None = None,
) -> Iterator[Image.Image]:
    """``images``, each that the encoder would take as ``same`` as the one before it changed
    in one pixel just enough not to be: the first pixel's alpha by 1/255 (transparent
    frames), else its red by ``step`` levels. ``previous``: the frame before the first."""
    for image in images:
        pixels = np.asarray(image)
        if previous is not None and same(pixels, previous):
            pixels = pixels.copy()
            channel = 3 if image.mode == "RGBA" else 0
            change = 1 if channel == 3 else step
            value = int(pixels[0, 0, channel])
            pixels[0, 0, channel] = value + change if value + change <= 255 else value - change
            image = Image.fromarray(pixels, mode=image.mode)
        previous = pixels
        yield image


def _identical(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.array_equal(a, b))


def _webp_same(a: np.ndarray, b: np.ndarray, tolerance: int) -> bool:
    """Whether libwebp takes ``(H, W, 3|4) uint8`` pictures ``a`` and ``b`` as the same
    (every alpha equal, every colour within ``tolerance``, weighted by alpha)."""
    if a.ndim == 3 and a.shape[2] == 4:
        if not np.array_equal(a[..., 3], b[..., 3]):
            return False
        weight = a[..., 3:].astype(np.int32)
        change = np.abs(a[..., :3].astype(np.int32) - b[..., :3]) * weight
        return bool((change <= tolerance * 255).all())
    return bool((np.abs(a.astype(np.int16) - b) <= tolerance).all())


class _Again:
    """Frames 1 .. count - 1 of ``source``, drawn anew each time they are walked.

    Pillow's APNG writer walks its frames twice (modes and sizes first), so
    it is given frames it can walk again: they are drawn again rather than
    all kept in memory. Progress is told on the second walk. A frame the
    same as the one before (``head`` before the first) is kept apart
    (:func:`_apart`), the same way on every walk.
    """

    def __init__(self, source: FrameSource, progress: Progress | None, head: Image.Image) -> None:
        self.source = source
        self.progress = progress
        self.head = np.asarray(head)
        self.walks = 0

    def __iter__(self) -> Iterator[Image.Image]:
        self.walks += 1
        return _apart(self._drawn(self.walks), _identical, 1, self.head)

    def _drawn(self, walk: int) -> Iterator[Image.Image]:
        for index in range(1, self.source.count):
            image = self.source.frame(index)
            if self.progress is not None and walk > 1:
                self.progress(index + 1, self.source.count)
            yield image


def _write_webp(path: Path, source: FrameSource, progress: Progress | None) -> None:
    tolerance = _webp_tolerance(WEBP_QUALITY)
    frames = _apart(
        _frames(source, progress),
        lambda a, b: _webp_same(a, b, tolerance),
        2 * tolerance + 2,  # past the tolerance, whatever else changed in the pixel
    )
    next(frames).save(
        path,
        format="WEBP",
        save_all=True,
        append_images=frames,
        duration=frame_durations_ms(source.count, source.fps),
        loop=0,
        quality=WEBP_QUALITY,
        method=4,
        background=(0, 0, 0, 0),
    )


def _write_apng(path: Path, source: FrameSource, progress: Progress | None) -> None:
    head = source.frame(0)
    head.save(
        path,
        format="PNG",
        save_all=True,
        append_images=_Again(source, progress, head),
        duration=frame_durations_ms(source.count, source.fps),
        loop=0,
        disposal=1 if head.mode == "RGBA" else 0,
        default_image=False,
    )


def _write_mp4(path: Path, source: FrameSource, progress: Progress | None) -> None:
    width, height = source.size
    if width % 2 or height % 2:
        raise UnusableInput(f"MP4 (H.264) needs an even width and height, not {width}x{height}")
    import av  # PyAV: its wheels carry FFmpeg with libx264.

    rate = Fraction(source.fps).limit_denominator(1001)
    with av.open(str(path), mode="w", format="mp4", options={"movflags": "+faststart"}) as box:
        stream = box.add_stream("libx264", rate=rate)
        stream.width, stream.height = width, height
        stream.pix_fmt = "yuv420p"
        stream.options = {"crf": "18", "preset": "medium", "tune": "animation"}
        for index, image in enumerate(_frames(source, progress)):
            frame = av.VideoFrame.from_image(_flatten(image))
            frame.pts = index
            box.mux(stream.encode(frame))
        box.mux(stream.encode(None))


def write_png(path: Path, image: Image.Image) -> None:
    """One PNG, atomically."""
    with write_atomically(path) as temporary:
        image.save(temporary, format="PNG")


def write_animation(
    path: str | Path,
    source: FrameSource,
    fmt: str | None = None,
    progress: Progress | None = None,
) -> int:
    """Write ``source`` to ``path`` as ``fmt`` (default: from the suffix); the frames written.

    ``frames`` writes ``path/frame_00000.png`` ... (the folder made if
    missing); ``png`` is refused here (a still is one frame: :func:`write_png`).
    ``progress(done, total)`` is called after each frame.
    """
    path = Path(path)
    fmt = format_for(path, fmt)
    if source.count <= 0:
        raise UnusableInput("no frames to write")
    if fmt == "png":
        raise UnusableInput(f"{path}: a PNG is a still; give a time or another format")
    if fmt == "frames":
        check_writable(path)
        for index, image in enumerate(_frames(source, progress)):
            write_png(path / f"frame_{index:05d}.png", image)
        return source.count
    try:
        with write_atomically(path) as temporary:
            writer = {"gif": _write_gif, "webp": _write_webp, "apng": _write_apng}.get(
                fmt, _write_mp4
            )
            writer(temporary, source, progress)
    except UnusableInput:
        raise
    except OSError as error:
        raise UnusableInput(f"{path}: cannot write: {error.strerror or error}") from None
    return source.count
