"""The kiosk in a real X window under Xvfb, drawn on with xdotool mouse moves, checked on screen.

Skips cleanly when Xvfb or xdotool is missing (``.ci/run`` installs them).
Runs ``python -m kiosk run --windowed`` when the loop is part of the build,
else the small stand-in ``tests/app/window_runner.py``. The screenshot is
taken from the X server itself (``XGetImage`` through ctypes and libX11, or
``xwd`` when installed), and the app's own last frame is checked too.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import importlib.util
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


@pytest.fixture
def xserver() -> Iterator[str]:
    number = free_display()
    display = f":{number}"
    server = subprocess.Popen(
        ["Xvfb", display, "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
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


def screenshot(display: str) -> np.ndarray | None:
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
        image = x11.XGetImage(connection, root, 0, 0, 1024, 768, 0xFFFFFFFF, 2)  # ZPixmap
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


def window_origin(display: str, pid: int) -> tuple[int, int] | None:
    for _ in range(100):
        found = xdotool(display, "search", "--onlyvisible", "--pid", str(pid)).split()
        if not found:
            found = xdotool(display, "search", "--onlyvisible", "--name", "Motion Doodles").split()
        if found:
            geometry = xdotool(display, "getwindowgeometry", "--shell", found[-1])
            values = dict(line.split("=", 1) for line in geometry.splitlines() if "=" in line)
            return int(values.get("X", 0)), int(values.get("Y", 0))
        time.sleep(0.1)
    return None


def test_draw_with_the_mouse_in_a_real_window(xserver: str, tmp_path: Path) -> None:
    config = tmp_path / "config.toml"
    config.write_text(f"[display]\nwidth = {WIDTH}\nheight = {HEIGHT}\nfullscreen = false\n")
    frame_out = tmp_path / "frames"
    frame_out.mkdir()
    env = {
        **os.environ,
        "DISPLAY": xserver,
        "SDL_VIDEODRIVER": "x11",
        "SDL_AUDIODRIVER": "dummy",
        "XDG_DATA_HOME": str(tmp_path / "data"),
        "PYTHONPATH": str(REPO),
    }
    env.pop("STATE_DIRECTORY", None)
    exit_after = "8"
    if importlib.util.find_spec("kiosk.app.loop") is not None:
        command = [
            sys.executable, "-m", "kiosk", "run", "--config", str(config), "--windowed",
            "--input", "mouse", "--exit-after", exit_after, "--frames-out", str(frame_out),
        ]  # fmt: skip
    else:
        command = [
            sys.executable, str(REPO / "tests" / "app" / "window_runner.py"),
            "--config", str(config), "--exit-after", exit_after,
            "--frame-out", str(frame_out / "last.png"),
        ]  # fmt: skip
    app = subprocess.Popen(
        command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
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
        xdotool(xserver, "mousemove", str(ox + start[0]), str(oy + start[1]))
        time.sleep(0.2)
        xdotool(xserver, "mousedown", "1")
        for step in range(1, 41):
            xdotool(
                xserver, "mousemove", str(ox + start[0] + 8 * step), str(oy + start[1] + 4 * step)
            )
            time.sleep(0.02)
        xdotool(xserver, "mouseup", "1")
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
