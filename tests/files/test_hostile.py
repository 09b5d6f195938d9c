"""Hostile files: every reproducer class of issue 14 ends in one line and exit 2 (or 0/3).

Each case is a real file mutated the way the audit mutated them (a field of
1e999, 100,000 nested brackets, a 300-digit hex value, a FIFO, a link to
``/dev/zero``...), run through the command line as a user would. A few run in
a subprocess with a 3 GiB address-space limit and a 60 s timeout, as the
issue's done-when asks. The hypothesis tests feed the readers the number
classes the audit found (huge, NaN, infinite, deeply nested, huge counts) and
check that they return or refuse, never crash.
"""

from __future__ import annotations

import io
import json
import math
import os
import resource
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drivers.evemu import EvemuError, parse_evemu, recording_from_evemu
from drivers.hidrecorder import parse_hid_recording
from drivers.limits import MAX_FILE_BYTES, FileRefused, read_regular_bytes
from kiosk.cli import main
from kiosk.errors import UnusableInput
from kiosk.files.inkml import decode_trace, read_inkml, write_inkml
from kiosk.files.session import read_session, write_session
from kiosk.strokes import Stroke

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data" / "hostile"
EXAMPLES = REPO / "examples"
HEADER = json.dumps(
    {
        "format": "motion-doodles-session",
        "version": 1,
        "device": {"name": "test"},
        "surface": {"width": 1920, "height": 1080},
    }
)


def one_line_exit(capsys: pytest.CaptureFixture[str], *argv: str | Path) -> tuple[int, str]:
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err
    assert len(err.splitlines()) <= 1, err
    return code, err


def session_text(*sample_lines: str) -> str:
    return "\n".join([HEADER, '{"phase": "character", "t": 0.0}', *sample_lines]) + "\n"


def stroke_lines(count: int = 5) -> list[str]:
    lines = [json.dumps({"s": [i * 0.01, 100.0 + 10 * i, 200.0, 0.5, 1, 1]}) for i in range(count)]
    lines.append(json.dumps({"s": [count * 0.01, 150.0, 200.0, 0.0, 0, 1]}))
    return lines


# --------------------------------------------------------------- the reproducers


@pytest.mark.parametrize(
    "text",
    [
        session_text('{"s":[1e999,1,1,0.5,1,1]}', *stroke_lines()),
        session_text('{"s":[0.1,1,1,0.5,1,1,0,0,1e999,0]}', *stroke_lines()),
        session_text("[" * 100_000 + "]" * 100_000, *stroke_lines()),
        session_text('{"s":' + "[" * 100_000 + "]" * 100_000 + "}", *stroke_lines()),
        HEADER.replace('"width": 1920', '"width": 1e999') + "\n" + "\n".join(stroke_lines()),
        HEADER.replace('"version": 1', '"version": 1e999') + "\n",
    ],
    ids=["field-1e999", "buttons-1e999", "nested", "nested-sample", "surface", "version"],
)
def test_bad_session_lines_are_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str
) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_text(text)
    code, err = one_line_exit(capsys, "convert", path, "--to", "jsonl", "-o", tmp_path / "o.jsonl")
    assert code == 2, err
    assert str(path) in err


def test_a_device_session_with_huge_ranges_is_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    header = json.loads(HEADER)
    header["units"] = "device"
    header["ranges"] = {"x_min": 0, "x_max": 1e999, "y_min": 0, "y_max": 10, "pressure_max": 1}
    path = tmp_path / "device.jsonl"
    path.write_text(json.dumps(header) + "\n" + "\n".join(stroke_lines()) + "\n")
    code, err = one_line_exit(capsys, "recognize", path)
    assert code == 2, err


def test_inkml_hex_value_of_300_digits_is_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (EXAMPLES / "cat.inkml").read_text()
    path = tmp_path / "hex.inkml"
    path.write_text(text.replace("<trace>", "<trace>#" + "f" * 300 + " 1 0, ", 1))
    code, err = one_line_exit(capsys, "recognize", path)
    assert code == 2, err
    assert "out of range" in err


def _events(replace: str = "", by: str = "") -> str:
    text = (DATA / "uc_logic.events").read_text()
    return text.replace(replace, by, 1) if replace else text


@pytest.mark.parametrize(
    ("old", "new", "why"),
    [
        ("0003 0000 9870", "0003 0000 100000000000000000000000", "32-bit"),
        ("0003 0000 9870", "0003 0000 100000000000000000", "32-bit"),
        ("E: 0.000000", "E: 1e308", "out of range"),
        ("E: 0.000000", "E: nan", "not a number"),
        ("A: 00 0 32767 0 0 235", "A: 00 32767 0 0 0 235", "above its maximum"),
        ("A: 00 0 32767 0 0 235", "A: 00 5 5 0 0 235", "empty or inverted"),
    ],
    ids=["value-1e23", "value-1e17", "time-1e308", "time-nan", "inverted", "empty"],
)
def test_evemu_values_out_of_range_are_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], old: str, new: str, why: str
) -> None:
    path = tmp_path / "bad.events"
    path.write_text(_events(old, new))
    for command in (["recognize", path], ["convert", path, "--to", "jsonl"]):
        code, err = one_line_exit(capsys, *command)
        assert code == 2, err
        assert why in err


def test_hid_recorder_times_out_of_range_are_skipped_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    lines = (DATA / "intuos_s.hid").read_text().splitlines()
    mangled = [
        ("E: nan " + line.split(" ", 2)[2]) if line.startswith("E:") else line for line in lines
    ]
    path = tmp_path / "nan.hid"
    path.write_text("\n".join(mangled) + "\n")
    out = tmp_path / "out.jsonl"
    code, err = one_line_exit(capsys, "convert", path, "--to", "jsonl", "-o", out)
    assert code == 2, err  # every report skipped: no pen data, not -9223372036854776 ms
    assert not out.exists() or "-9223372036854776" not in out.read_text()
    huge = [line.replace("E: 10.6", "E: 1e308", 1) for line in lines]
    path.write_text("\n".join(huge) + "\n")
    interfaces = parse_hid_recording(huge)
    assert all(math.isfinite(t) and t < 1e10 for i in interfaces for t, _ in i.reports)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
def test_fifo_and_device_links_are_refused_without_blocking(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fifo = tmp_path / "drawing.inkml"
    os.mkfifo(fifo)
    zero = tmp_path / "zero.jsonl"
    zero.symlink_to("/dev/zero")
    for path in (fifo, zero):
        for command in (["recognize", path], ["convert", path, "--to", "inkml"]):
            code, err = one_line_exit(capsys, *command)
            assert code == 2, err
            assert "not a regular file" in err
    with pytest.raises(FileRefused):
        read_regular_bytes(zero)
    with pytest.raises(UnusableInput, match="not a regular file"):
        read_session(zero)


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    big = tmp_path / "big.jsonl"
    with big.open("wb") as handle:  # sparse: no disk used
        handle.truncate(MAX_FILE_BYTES + 1)
    code, err = one_line_exit(capsys, "recognize", big)
    assert code == 2 and "MiB" in err
    with pytest.raises(FileRefused, match="MiB"):
        read_regular_bytes(big)
    assert read_regular_bytes(EXAMPLES / "cat.inkml") == (EXAMPLES / "cat.inkml").read_bytes()


def test_convert_refuses_what_inkml_cannot_hold(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "far.jsonl"
    lines = [json.dumps({"s": [i * 0.01, 1e17 * (i + 1), 200.0, 0.5, 1, 1]}) for i in range(5)]
    path.write_text(session_text(*lines, json.dumps({"s": [0.1, 1e17, 1.0, 0.0, 0, 1]})))
    out = tmp_path / "far.inkml"
    code, err = one_line_exit(capsys, "convert", path, "--to", "inkml", "-o", out)
    assert code == 2, err
    assert "cannot be written" in err


def _limited(address_space: int) -> None:  # pragma: no cover - runs in the child
    resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))


@pytest.mark.skipif(sys.platform != "linux", reason="RLIMIT_AS is Linux's")
def test_reproducers_within_60_s_and_3_gib(tmp_path: Path) -> None:
    """The heavy classes, each in a child process limited as the issue's done-when says."""
    nested = tmp_path / "nested.jsonl"
    nested.write_text(session_text("[" * 100_000 + "]" * 100_000, *stroke_lines()))
    traces = tmp_path / "traces.inkml"
    trace = ", ".join(f"{x} {x % 7} {x}" for x in range(12))
    traces.write_text(
        '<ink xmlns="http://www.w3.org/2003/InkML">' + f"<trace>{trace}</trace>" * 10_000 + "</ink>"
    )
    huge = tmp_path / "huge.jsonl"
    lines = []
    for k, exponent in enumerate((6, 20, 50, 100, 300)):
        lines += [
            json.dumps({"s": [k + i * 0.01, 10.0**exponent * (i + 1), 10.0**exponent, 0.5, 1, 1]})
            for i in range(8)
        ]
        lines.append(json.dumps({"s": [k + 0.5, 1.0, 1.0, 0.0, 0, 1]}))
    huge.write_text(session_text(*lines))
    for path in (nested, traces, huge):
        result = subprocess.run(
            [sys.executable, "-m", "kiosk", "recognize", str(path)],
            capture_output=True,
            text=True,
            cwd=REPO,
            timeout=60,
            preexec_fn=lambda: _limited(3 * 2**30),
        )
        assert result.returncode in (0, 2, 3), result.stderr
        assert "Traceback" not in result.stderr
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr


# ---------------------------------------------------------------- fuzz the readers

#: The number classes the audit used: huge, tiny, NaN, infinite, long digit strings.
NUMBER_TEXT = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["1e999", "-1e999", "1e308", "NaN", "Infinity", "-0", "9" * 400, "1e-400"]),
    st.integers(min_value=-(10**30), max_value=10**30).map(str),
)
NESTING = st.integers(min_value=1, max_value=20_000).map(lambda n: "[" * n + "]" * n)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    values=st.lists(st.one_of(NUMBER_TEXT, NESTING), min_size=1, max_size=12),
    where=st.sampled_from(["s", "phase", "header"]),
)
def test_session_reader_returns_or_refuses(tmp_path_factory, values, where) -> None:
    path = tmp_path_factory.mktemp("fuzz") / "fuzz.jsonl"
    joined = ",".join(values)
    if where == "s":
        body = f'{{"s":[{joined}]}}'
        text = session_text(body, *stroke_lines())
    elif where == "phase":
        text = session_text(f'{{"phase": "motion", "t": {values[0]}}}', *stroke_lines())
    else:
        text = HEADER.replace('"height": 1080', f'"height": {values[0]}') + "\n"
    path.write_text(text)
    try:
        session = read_session(path)
    except UnusableInput as error:
        assert "\n" not in error.message
        return
    for sample in session.samples:
        assert math.isfinite(sample.time) and math.isfinite(sample.x) and math.isfinite(sample.y)
    try:
        width, height = session.surface
    except UnusableInput:
        return
    assert width > 0 and 0 < height <= 32768


@settings(max_examples=80, deadline=None)
@given(
    tokens=st.lists(
        st.one_of(
            NUMBER_TEXT,
            st.text("0123456789abcdefABCDEF", min_size=1, max_size=400).map(lambda h: "#" + h),
            st.sampled_from(["?", "*", "T", "F", "'", '"', "!"]),
        ),
        min_size=1,
        max_size=40,
    ),
    channels=st.integers(min_value=1, max_value=4),
)
def test_inkml_trace_decoder_returns_or_refuses(tokens, channels) -> None:
    text = " ".join(tokens)
    try:
        values = decode_trace(text, channels)
    except ValueError:
        return
    assert values.ndim == 2 and values.shape[1] == channels


@settings(max_examples=40, deadline=None)
@given(
    count=st.integers(min_value=0, max_value=3000),
    value=NUMBER_TEXT,
    depth=st.integers(min_value=0, max_value=5000),
)
def test_inkml_reader_with_huge_counts_and_nesting_returns_or_refuses(count, value, depth) -> None:
    trace = f"<trace>1 2, {value} 3, 4 5</trace>"
    document = (
        '<ink xmlns="http://www.w3.org/2003/InkML">'
        + "<traceGroup>" * depth
        + trace * max(1, count)
        + "</traceGroup>" * depth
        + "</ink>"
    ).encode()
    try:
        strokes = read_inkml(document)
    except UnusableInput as error:
        assert "\n" not in error.message
        return
    assert all(np.isfinite(s.points).all() for s in strokes)


EVEMU_HEAD = (
    "N: fuzz pen\nI: 0003 0001 0002 0001\n"
    "A: 00 0 1000 0 0 10\nA: 01 0 1000 0 0 10\nA: 18 0 255 0 0 0\n"
)


@settings(max_examples=60, deadline=None)
@given(
    stamp=NUMBER_TEXT,
    value=st.one_of(NUMBER_TEXT, st.integers(min_value=-(2**70), max_value=2**70).map(str)),
    minimum=st.integers(min_value=-(2**40), max_value=2**40),
    maximum=st.integers(min_value=-(2**40), max_value=2**40),
)
def test_evemu_reader_returns_or_refuses(stamp, value, minimum, maximum) -> None:
    text = EVEMU_HEAD.replace("A: 00 0 1000", f"A: 00 {minimum} {maximum}") + (
        f"E: {stamp} 0001 014a 1\nE: 0.1 0003 0000 {value}\nE: 0.1 0003 0001 500\n"
        "E: 0.1 0000 0000 0\n"
    )
    try:
        recording = recording_from_evemu(parse_evemu(text))
    except EvemuError:
        return
    assert recording.ranges.x_min < recording.ranges.x_max
    for frame in recording.frames:
        assert math.isfinite(frame.time) and abs(frame.time) <= 1e10
        assert -(2**31) <= frame.x < 2**31


# ------------------------------------------------------- what convert writes reads back

COORDINATE = st.floats(min_value=-1e7, max_value=1e7, allow_nan=False)


@st.composite
def strokes(draw: st.DrawFn) -> list[Stroke]:
    result = []
    clock = draw(st.floats(min_value=0.0, max_value=1e6))
    for _ in range(draw(st.integers(min_value=1, max_value=4))):
        n = draw(st.integers(min_value=1, max_value=8))
        points = draw(st.lists(st.tuples(COORDINATE, COORDINATE), min_size=n, max_size=n))
        steps = draw(st.lists(st.floats(min_value=0.0, max_value=100.0), min_size=n, max_size=n))
        times = clock + np.cumsum(steps)
        clock = float(times[-1]) + 0.01
        pressure = draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n))
        result.append(Stroke.from_points(points, times, pressure))
    return result


@settings(max_examples=60, deadline=None)
@given(drawn=strokes(), encoding=st.sampled_from(["explicit", "difference"]))
def test_what_write_inkml_writes_reads_back(drawn: list[Stroke], encoding: str) -> None:
    out = io.StringIO()
    write_inkml(drawn, out, encoding=encoding)  # type: ignore[arg-type]
    back = read_inkml(out.getvalue())
    assert len(back) == len(drawn)
    origin = float(drawn[0].times[0])
    for a, b in zip(drawn, back, strict=True):
        np.testing.assert_allclose(b.points, a.points, atol=0.006)
        np.testing.assert_allclose(b.times, a.times - origin, atol=2e-6, rtol=1e-12)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(drawn=strokes())
def test_what_write_session_writes_reads_back(tmp_path_factory, drawn: list[Stroke]) -> None:
    from kiosk.files.session import PRESEGMENTED, samples_from_strokes

    path = tmp_path_factory.mktemp("rt") / "rt.jsonl"
    samples = samples_from_strokes(drawn)
    write_session(path, samples, {"name": "t"}, (1920, 1080), header={"segmenter": PRESEGMENTED})
    back = read_session(path)
    assert len(back.samples) == len(samples)
    for a, b in zip(samples, back.samples, strict=True):
        assert b.tip_down == a.tip_down
        assert abs(b.x - a.x) <= 0.006 and abs(b.y - a.y) <= 0.006
        assert abs(b.time - a.time) <= 1e-6 * max(1.0, abs(a.time)) + 1e-6


def test_convert_of_every_small_recording_reads_back(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for source in sorted(DATA.glob("*.*")):
        if source.suffix == ".md":
            continue
        for target in ("jsonl", "inkml"):
            out = tmp_path / f"{source.stem}.{target}"
            code, err = one_line_exit(capsys, "convert", source, "--to", target, "-o", out)
            assert code == 0, err
            again = tmp_path / f"{source.stem}.again.{'inkml' if target == 'jsonl' else 'jsonl'}"
            code, err = one_line_exit(capsys, "convert", out, "--to", again.suffix[1:], "-o", again)
            assert code == 0, err


def test_the_session_is_synced_at_pen_up_and_phase_change(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from drivers.sample import PenSample
    from kiosk.files import session as session_module

    synced: list[int] = []
    real_fsync = os.fsync

    def counting(fd: int) -> None:
        synced.append(fd)
        real_fsync(fd)

    monkeypatch.setattr(session_module.os, "fsync", counting)
    path = tmp_path / "visit.jsonl"
    writer = session_module.SessionWriter(path, "test", (1920, 1080))
    writer.sync()
    before = len(synced)
    writer.sample(PenSample(0.0, 1.0, 2.0, 0.5, True, True))
    writer.sample(PenSample(0.01, 2.0, 2.0, 0.5, True, True))
    writer.sample(PenSample(0.02, 2.0, 2.0, 0.0, False, True))  # pen-up: flushed, then synced
    writer.sync()
    assert len(synced) > before
    assert len(read_session(path).samples) == 3  # on the disk while the writer is open
    writer.phase("motion")
    writer.close()
    assert len(read_session(path).phases) == 1
    writer.close()  # twice is harmless
