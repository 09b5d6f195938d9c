"""The kiosk in a real X window under Xvfb, drawn on with xdotool mouse moves, checked on screen.

Skips cleanly when Xvfb or xdotool is missing (``.ci/run`` installs them).
Runs ``python -m kiosk run``: an 800x600 surface in a window on a 1024x768
screen (SDL's own scaling), and the default 1920x1080 surface on a 1280x720
screen, windowed and fullscreen, and fullscreen on 1600x1000 (letterboxed),
where the kiosk must scale it down itself and map the mouse back. The
screenshot is taken from the X server itself (``XGetImage`` through ctypes
and libX11), and the app's own last frame is checked too.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pygame
import pytest

REPO = Path(__file__).resolve().parents[2]
WIDTH, HEIGHT = 800, 600

pytestmark = pytest.mark.skipif(
    shutil.which("Xvfb") is None or shutil.which("xdotool") is None,
    reason="Xvfb and xdotool are not installed",
)


def free_display() -> int:
    for number in range(90, 160):
        if (
            not Path(f"/tmp/.X11-unix/X{number}").exists()
            and not Path(f"/tmp/.X{number}-lock").exists()
        ):
            return number
    pytest.skip("no free X display number")


SCREEN = (1024, 768)


@pytest.fixture
def screen_size(request: pytest.FixtureRequest) -> tuple[int, int]:
    """The Xvfb screen's size: ``SCREEN`` unless the test is parametrized indirectly."""
    return tuple(getattr(request, "param", SCREEN))  # type: ignore[return-value]


@pytest.fixture
def xserver(screen_size: tuple[int, int]) -> Iterator[str]:
    number = free_display()
    display = f":{number}"
    geometry = f"{screen_size[0]}x{screen_size[1]}x24"
    # -noreset: by default the server resets whenever its last client disconnects, and a
    # client that connects during the reset is refused. Each xdotool poll is such a client,
    # and on a busy machine the kiosk opened its display in that window ("x11 not available").
    server = subprocess.Popen(
        ["Xvfb", display, "-screen", "0", geometry, "-nolisten", "tcp", "-noreset"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        for _ in range(100):
            if Path(f"/tmp/.X11-unix/X{number}").exists():
                break
            if server.poll() is not None:
                pytest.skip("Xvfb did not start")
            time.sleep(0.05)
        else:
            pytest.skip("Xvfb did not come up")
        yield display
    finally:
        server.terminate()
        server.wait(timeout=10)


class _XImage(ctypes.Structure):
    _fields_ = [
        ("width", ctypes.c_int),
        ("height", ctypes.c_int),
        ("xoffset", ctypes.c_int),
        ("format", ctypes.c_int),
        ("data", ctypes.POINTER(ctypes.c_ubyte)),
        ("byte_order", ctypes.c_int),
        ("bitmap_unit", ctypes.c_int),
        ("bitmap_bit_order", ctypes.c_int),
        ("bitmap_pad", ctypes.c_int),
        ("depth", ctypes.c_int),
        ("bytes_per_line", ctypes.c_int),
        ("bits_per_pixel", ctypes.c_int),
    ]


def screenshot(display: str, size: tuple[int, int] = SCREEN) -> np.ndarray | None:
    """The X screen as ``(H, W, 3) uint8`` RGB, from the server (None when we cannot)."""
    library = ctypes.util.find_library("X11")
    if library is None:
        return None
    x11 = ctypes.CDLL(library)
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XDefaultRootWindow.restype = ctypes.c_ulong
    x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
    x11.XGetImage.restype = ctypes.POINTER(_XImage)
    x11.XGetImage.argtypes = [
        ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_int,
        ctypes.c_uint, ctypes.c_uint, ctypes.c_ulong, ctypes.c_int,
    ]  # fmt: skip
    x11.XDestroyImage = getattr(x11, "XDestroyImage", None)
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    connection = x11.XOpenDisplay(display.encode())
    if not connection:
        return None
    try:
        root = x11.XDefaultRootWindow(connection)
        image = x11.XGetImage(connection, root, 0, 0, size[0], size[1], 0xFFFFFFFF, 2)  # ZPixmap
        if not image:
            return None
        info = image.contents
        if info.bits_per_pixel != 32:
            return None
        raw = np.ctypeslib.as_array(info.data, shape=(info.height * info.bytes_per_line,))
        pixels = raw.reshape(info.height, info.bytes_per_line)[:, : info.width * 4]
        bgrx = pixels.reshape(info.height, info.width, 4).copy()
        return bgrx[:, :, [2, 1, 0]]
    finally:
        x11.XCloseDisplay(connection)


def xdotool(display: str, *args: str) -> str:
    result = subprocess.run(
        ["xdotool", *args],
        env={**os.environ, "DISPLAY": display},
        capture_output=True,
        text=True,
        timeout=20,
    )
    return result.stdout


def window_geometry(display: str, pid: int) -> tuple[int, int, int, int] | None:
    """The kiosk window's ``(x, y, width, height)`` on the screen, once it shows."""
    for _ in range(300):
        found = xdotool(display, "search", "--onlyvisible", "--pid", str(pid)).split()
        if not found:
            found = xdotool(display, "search", "--onlyvisible", "--name", "Motion Doodles").split()
        if found:
            geometry = xdotool(display, "getwindowgeometry", "--shell", found[-1])
            values = dict(line.split("=", 1) for line in geometry.splitlines() if "=" in line)
            return (
                int(values.get("X", 0)),
                int(values.get("Y", 0)),
                int(values.get("WIDTH", 0)),
                int(values.get("HEIGHT", 0)),
            )
        time.sleep(0.1)
    return None


def window_origin(display: str, pid: int) -> tuple[int, int] | None:
    geometry = window_geometry(display, pid)
    return None if geometry is None else geometry[:2]


def kiosk_env(display: str, tmp_path: Path) -> dict[str, str]:
    env = {
        **os.environ,
        "DISPLAY": display,
        "SDL_VIDEODRIVER": "x11",
        "SDL_AUDIODRIVER": "dummy",
        "XDG_DATA_HOME": str(tmp_path / "data"),
        "PYTHONPATH": str(REPO),
    }
    env.pop("STATE_DIRECTORY", None)
    return env


def drag(display: str, points: list[tuple[int, int]]) -> None:
    """Mouse down at the first point, through the others, up at the last (screen pixels).

    One xdotool process runs the whole chain: on a busy machine forty processes
    would take longer than the kiosk runs.
    """
    chain = ["mousemove", str(points[0][0]), str(points[0][1]), "sleep", "0.2", "mousedown", "1"]
    for x, y in points[1:]:
        chain += ["mousemove", str(x), str(y), "sleep", "0.02"]
    xdotool(display, *chain, "mouseup", "1")


def test_draw_with_the_mouse_in_a_real_window(xserver: str, tmp_path: Path) -> None:
    config = tmp_path / "config.toml"
    config.write_text(f"[display]\nwidth = {WIDTH}\nheight = {HEIGHT}\nfullscreen = false\n")
    frame_out = tmp_path / "frames"
    frame_out.mkdir()
    command = [
        sys.executable, "-m", "kiosk", "run", "--config", str(config), "--windowed",
        "--input", "mouse", "--exit-after", "12", "--frames-out", str(frame_out),
    ]  # fmt: skip
    app = subprocess.Popen(
        command, env=kiosk_env(xserver, tmp_path), stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        origin = window_origin(xserver, app.pid)
        if origin is None:
            app.kill()
            _, err = app.communicate()
            pytest.fail(f"no window appeared: {err[-2000:]}")
        ox, oy = origin
        time.sleep(1.0)  # the first frames
        # A diagonal stroke across the canvas: pen down, moves, pen up.
        start = (200, 200)
        drag(xserver, [(ox + start[0] + 8 * s, oy + start[1] + 4 * s) for s in range(41)])
        xdotool(xserver, "mousemove", str(ox + 700), str(oy + 80))
        time.sleep(1.0)
        shot = screenshot(xserver)
        _, err = app.communicate(timeout=60)
    finally:
        if app.poll() is None:
            app.kill()
            app.communicate()
    assert app.returncode == 0, err[-2000:]
    assert "Traceback" not in err

    def check(image: np.ndarray, where: str) -> None:
        # Dark ink along the line the mouse drew, paper well away from it.
        ink = [image[start[1] + 4 * s, start[0] + 8 * s] for s in range(5, 36, 3)]
        dark = sum(int(p.max()) < 120 for p in ink)
        assert dark >= len(ink) - 2, f"{where}: no ink along the stroke ({ink})"
        assert image[start[1] + 120, start[0]].min() > 200, f"{where}: paper is not blank"
        # The draw screen's title bar (dark blue) across the top: the visit has started.
        assert tuple(image[10, WIDTH // 4]) == (40, 60, 90), f"{where}: no title bar"

    frames = sorted(frame_out.glob("*.png"))
    assert frames, "the app saved no frame"
    last = pygame.surfarray.array3d(pygame.image.load(str(frames[-1]))).transpose(1, 0, 2)
    check(last, "the app's frame")
    if shot is not None:
        Image = pytest.importorskip("PIL.Image")
        Image.fromarray(shot).save(tmp_path / "screenshot.png")
        check(shot[oy : oy + HEIGHT, ox : ox + WIDTH], "the X screenshot")


#: The default drawing surface, bigger than the small screens below.
SURFACE = (1920, 1080)
BAR = (40, 60, 90)
PAPER = (250, 248, 240)


#: Points along the stroke the larger-screen test draws, in surface pixels.
STROKE_PROBES = [(600 + 10 * s, 500 + 5 * s) for s in range(4, 37, 4)]


def _near(pixel: np.ndarray, colour: tuple[int, int, int], tolerance: int = 12) -> bool:
    return bool(np.all(np.abs(pixel.astype(int) - np.array(colour)) <= tolerance))


def inked(image: np.ndarray, points: list[tuple[int, int]]) -> bool:
    """Ink (live or finished, not paper) at all but two of ``points`` (x, y) of ``image``."""
    return sum(int(image[y, x].min()) < 200 for x, y in points) >= len(points) - 2


@pytest.mark.parametrize(
    ("screen_size", "fullscreen"),
    [((1280, 720), False), ((1280, 720), True), ((1600, 1000), True)],
    indirect=["screen_size"],
    ids=["1280x720-windowed", "1280x720-fullscreen", "1600x1000-fullscreen"],
)
def test_the_whole_surface_shows_on_a_smaller_screen(
    xserver: str, screen_size: tuple[int, int], fullscreen: bool, tmp_path: Path
) -> None:
    """A 1920x1080 surface on a smaller screen: scaled down, all of it on screen, mouse mapped."""
    config = tmp_path / "config.toml"
    config.write_text(f"[display]\nfullscreen = {str(fullscreen).lower()}\n")
    frame_out = tmp_path / "frames"
    frame_out.mkdir()
    command = [
        sys.executable, "-m", "kiosk", "run", "--config", str(config), "--input", "mouse",
        "--exit-after", "12", "--frames-out", str(frame_out),
        *([] if fullscreen else ["--windowed"]),
    ]  # fmt: skip
    app = subprocess.Popen(
        command, env=kiosk_env(xserver, tmp_path), stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        geometry = window_geometry(xserver, app.pid)
        if geometry is None:
            app.kill()
            _, err = app.communicate()
            pytest.fail(f"no window appeared: {err[-2000:]}")
        wx, wy, ww, wh = geometry
        time.sleep(1.5)  # the first frames
        # Where the surface shows in the window: scaled to fit, centred, aspect kept.
        scale = min(ww / SURFACE[0], wh / SURFACE[1])
        left = wx + (ww - SURFACE[0] * scale) / 2
        top = wy + (wh - SURFACE[1] * scale) / 2

        def on_screen(x: float, y: float) -> tuple[int, int]:
            return round(left + x * scale), round(top + y * scale)

        # A stroke across the canvas, in surface pixels (600, 500) -> (1000, 700).
        drag(xserver, [on_screen(600 + 10 * s, 500 + 5 * s) for s in range(41)])
        xdotool(xserver, "mousemove", *map(str, on_screen(1500, 160)))
        # A busy machine draws the stroke a little late: look until it is all there.
        shot = screenshot(xserver, screen_size)
        for _ in range(20):
            if shot is None or inked(shot, [on_screen(*p) for p in STROKE_PROBES]):
                break
            time.sleep(0.4)
            shot = screenshot(xserver, screen_size)
        _, err = app.communicate(timeout=60)
    finally:
        if app.poll() is None:
            app.kill()
            app.communicate()
    assert app.returncode == 0, err[-2000:]
    assert "Traceback" not in err
    # The window fits the screen, and the surface is scaled down into it.
    assert wx >= 0 and wy >= 0 and wx + ww <= screen_size[0] and wy + wh <= screen_size[1]
    assert scale < 1.0
    if fullscreen:
        assert (ww, wh) == screen_size

    # The app's own frame is the full 1920x1080 surface, with the stroke where it was drawn.
    frames = sorted(frame_out.glob("*.png"))
    assert frames, "the app saved no frame"
    last = pygame.surfarray.array3d(pygame.image.load(str(frames[-1]))).transpose(1, 0, 2)
    assert last.shape[:2] == (SURFACE[1], SURFACE[0])
    ink = [last[y, x] for x, y in STROKE_PROBES]
    assert sum(int(p.max()) < 120 for p in ink) >= len(ink) - 2, f"no ink on the stroke: {ink}"
    assert tuple(last[10, 100]) == BAR

    assert shot is not None, "no screenshot from the X server"
    Image = pytest.importorskip("PIL.Image")
    Image.fromarray(shot).save(tmp_path / "screenshot.png")
    # Every edge of the surface is on the screen: the title bar's top corners and the
    # bottom bar's corners show, as does the paper in the middle; the stroke too.
    inset = 6
    for x, y, colour in [
        (inset, inset, BAR),
        (SURFACE[0] - inset, inset, BAR),
        (inset, SURFACE[1] - inset, (225, 222, 212)),
        (SURFACE[0] - inset, SURFACE[1] - inset, (225, 222, 212)),
        (300, 800, PAPER),
    ]:
        sx, sy = on_screen(x, y)
        assert _near(shot[sy, sx], colour), f"surface ({x}, {y}) at screen ({sx}, {sy})"
    # The stroke shows where the mouse drew it: the mouse was mapped back onto the surface.
    points = [on_screen(*p) for p in STROKE_PROBES]
    assert inked(shot, points), f"no ink on screen: {[shot[y, x] for x, y in points]}"
    if top - wy >= 2:  # letterboxed: black bars above and below the surface
        assert shot[wy + 1, wx + ww // 2].max() < 20
        assert shot[wy + wh - 2, wx + ww // 2].max() < 20
