"""InkML: every value encoding, contexts, trace groups, times, errors, round trips."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.raw import AxisRanges, RawPenFrame, Recording
from kiosk.errors import UnusableInput
from kiosk.files.inkml import (
    _decode_plain,
    _decode_tokens,
    decode_trace,
    pen_down_runs,
    read_inkml,
    write_device_inkml,
    write_inkml,
)
from kiosk.strokes import Stroke

NS = 'xmlns="http://www.w3.org/2003/InkML"'


def ink(body: str) -> bytes:
    return f"<ink {NS}>{body}</ink>".encode()


XY = '<traceFormat><channel name="X"/><channel name="Y" type="decimal"/></traceFormat>'


# ---------------------------------------------------------------- encodings


def test_the_recommendations_example_with_first_and_second_differences() -> None:
    # X 1125, 1148, 1178, ...: explicit, then velocities, then accelerations.
    values = decode_trace("1125 18432,'23'43,\"7\"-8,3-5,7-3", 2)
    np.testing.assert_array_equal(
        values, [[1125, 18432], [1148, 18475], [1178, 18510], [1211, 18540], [1251, 18567]]
    )


def test_values_run_together_where_a_sign_or_mark_separates_them() -> None:
    np.testing.assert_array_equal(decode_trace("3-5,-2-7", 2), [[3, -5], [-2, -7]])
    np.testing.assert_array_equal(decode_trace("10 10,'1'-1,2 2", 2), [[10, 10], [11, 9], [13, 11]])
    np.testing.assert_array_equal(decode_trace("1.5.5,.25 1e1", 2), [[1.5, 0.5], [0.25, 10]])


def test_explicit_mark_ends_a_difference_run_for_its_channel_only() -> None:
    values = decode_trace("0 0,'1'1,!5 1,1 1", 2)
    # X back to explicit (5, then 1), Y stays a first difference (1, 2, 3).
    np.testing.assert_array_equal(values, [[0, 0], [1, 1], [5, 2], [1, 3]])


def test_second_difference_directly_after_explicit_values_uses_their_velocity() -> None:
    values = decode_trace('0, 2, "1, 0, -3', 1)
    np.testing.assert_array_equal(values[:, 0], [0, 2, 5, 8, 8])


def test_hex_booleans_wildcard_and_unknown() -> None:
    values = decode_trace("#1F T 3, * F ?, -#A T 4", 3)
    assert values[0].tolist() == [31, 1, 3]
    assert values[1, 0] == 31 and values[1, 1] == 0 and np.isnan(values[1, 2])
    assert values[2].tolist() == [-10, 1, 4]


def test_leading_plus_and_whitespace_everywhere() -> None:
    values = decode_trace("  +1\n\t2 ,\n 3 - 4  ", 2)
    np.testing.assert_array_equal(values, [[1, 2], [3, -4]])


@pytest.mark.parametrize("text", ["1 2 3", "1, 2", "1 2,'", "1 2, x 3", "1 2,''3 4", "NaN 1"])
def test_bad_trace_text_is_rejected(text: str) -> None:
    with pytest.raises(ValueError):
        decode_trace(text, 2)


@st.composite
def encoded_traces(draw: st.DrawFn) -> tuple[str, np.ndarray]:
    """Integer channel values and a trace text encoding them with marks chosen at random."""
    channels = draw(st.integers(1, 4))
    count = draw(st.integers(1, 30))
    values = np.array(
        draw(
            st.lists(
                st.lists(st.integers(-5000, 5000), min_size=channels, max_size=channels),
                min_size=count,
                max_size=count,
            )
        ),
        dtype=np.int64,
    ).reshape(count, channels)
    modes = ["!"] * channels
    points = []
    for i in range(count):
        text = ""
        for c in range(channels):
            choices = ["!"] + (["'"] if i >= 1 else []) + (['"'] if i >= 2 else [])
            mode = draw(st.sampled_from(choices))
            if mode == "!":
                number = values[i, c]
            elif mode == "'":
                number = values[i, c] - values[i - 1, c]
            else:
                number = values[i, c] - 2 * values[i - 1, c] + values[i - 2, c]
            mark = "" if mode == modes[c] and draw(st.booleans()) else mode
            modes[c] = mode
            token = f"{mark}{number}"
            glue = "" if text == "" or mark or token.startswith("-") else " "
            if glue == "" and text and draw(st.booleans()):
                glue = draw(st.sampled_from([" ", "\n", "\t "]))
            text += glue + token
        points.append(text)
    separator = draw(st.sampled_from([",", ", ", " ,\n"]))
    return separator.join(points), values


@settings(max_examples=200, deadline=None)
@given(encoded_traces())
def test_any_mix_of_encodings_decodes_to_the_values(trace: tuple[str, np.ndarray]) -> None:
    text, values = trace
    np.testing.assert_array_equal(decode_trace(text, values.shape[1]), values)
    # The numpy decoder of marked numbers and the general one agree.
    np.testing.assert_array_equal(_decode_tokens(text, values.shape[1], None), values)


@settings(max_examples=300, deadline=None)
@given(
    st.text(alphabet="0123456789 ,.-+eE\n", max_size=60),
    st.integers(min_value=1, max_value=3),
)
def test_the_fast_decoder_of_plain_numbers_reads_what_the_general_one_reads(
    text: str, channels: int
) -> None:
    fast = _decode_plain(text, channels)
    if fast is not None:  # None: the general decoders take over
        np.testing.assert_array_equal(fast, _decode_tokens(text, channels, None))


@pytest.mark.parametrize(
    "text",
    [
        " " * 100_000 + "x",
        "1" * 50_000 + "?x",
        " -" * 50_000,
        "1e" * 50_000,
        "'" * 50_000 + "1",
        "1 2," * 20_000 + "x",
    ],
)
def test_long_hostile_trace_text_is_refused(text: str) -> None:
    # Each would take hours with a backtracking tokenizer.
    with pytest.raises(ValueError):
        decode_trace(text, 2)


# ---------------------------------------------------------------- documents


def test_trace_format_directly_in_ink_with_time_in_seconds_and_force_range() -> None:
    document = ink(
        '<traceFormat><channel name="X"/><channel name="Y"/>'
        '<channel name="T" units="s"/><channel name="F" min="0" max="1024"/></traceFormat>'
        "<trace>1 2 0.5 512, 3 4 0.51 1024</trace>"
    )
    (stroke,) = read_inkml(document)
    np.testing.assert_array_equal(stroke.points, [[1, 2], [3, 4]])
    np.testing.assert_allclose(stroke.times, [0.5, 0.51])
    np.testing.assert_allclose(stroke.pressure, [0.5, 1.0])


def test_context_with_ink_source_referenced_by_context_ref() -> None:
    document = ink(
        '<definitions><context xml:id="c1"><inkSource xml:id="s1"><traceFormat>'
        '<channel name="T" type="integer"/><channel name="X"/><channel name="Y"/>'
        '<channel name="F" type="integer" max="255"/>'
        "</traceFormat></inkSource></context></definitions>"
        '<trace contextRef="#c1">100 5 6 51, 110 7 8 255</trace>'
    )
    (stroke,) = read_inkml(document)
    np.testing.assert_array_equal(stroke.points, [[5, 6], [7, 8]])
    np.testing.assert_allclose(stroke.times, [0.1, 0.11])  # default units ms
    np.testing.assert_allclose(stroke.pressure, [0.2, 1.0])


@pytest.mark.parametrize(
    "definitions",
    [
        # A context naming its trace format by reference.
        '<traceFormat xml:id="tf"><channel name="Y"/><channel name="X"/></traceFormat>'
        '<context xml:id="c1" traceFormatRef="#tf"/>',
        # A context naming an ink source by reference.
        '<inkSource xml:id="src"><traceFormat><channel name="Y"/><channel name="X"/>'
        '</traceFormat></inkSource><context xml:id="c1" inkSourceRef="#src"/>',
        # A context inheriting from another context.
        '<context xml:id="c0"><traceFormat><channel name="Y"/><channel name="X"/>'
        '</traceFormat></context><context xml:id="c1" contextRef="#c0"/>',
    ],
)
def test_references_between_definitions(definitions: str) -> None:
    document = ink(f'<definitions>{definitions}</definitions><trace contextRef="#c1">1 2</trace>')
    (stroke,) = read_inkml(document)
    np.testing.assert_array_equal(stroke.points, [[2, 1]])  # Y was declared first


def test_trace_groups_nest_in_document_order_and_pass_their_context_on() -> None:
    document = ink(
        '<definitions><context xml:id="swapped"><traceFormat><channel name="Y"/>'
        '<channel name="X"/></traceFormat></context></definitions>'
        "<trace>1 1</trace>"
        '<traceGroup><trace>2 2</trace><traceGroup contextRef="#swapped">'
        "<trace>3 30</trace><traceGroup><trace>4 40</trace></traceGroup></traceGroup>"
        "<trace>5 50</trace></traceGroup><trace>6 6</trace>"
    )
    strokes = read_inkml(document)
    assert [s.points[0].tolist() for s in strokes] == [
        [1, 1],
        [2, 2],
        [30, 3],
        [40, 4],
        [5, 50],
        [6, 6],
    ]


def test_context_in_the_stream_changes_the_format_of_what_follows() -> None:
    document = ink(
        "<trace>1 2</trace>"
        '<context><traceFormat><channel name="X"/><channel name="Y"/><channel name="F"/>'
        "</traceFormat></context><trace>3 4 0.5</trace>"
    )
    strokes = read_inkml(document)
    np.testing.assert_array_equal(strokes[1].points, [[3, 4]])
    np.testing.assert_allclose(strokes[1].pressure, [0.5])


def test_no_time_channel_gives_a_nominal_200_hz_across_strokes() -> None:
    strokes = read_inkml(ink(XY + "<trace>0 0, 1 1, 2 2</trace><trace>5 5, 6 6</trace>"))
    np.testing.assert_allclose(strokes[0].times, [0, 0.005, 0.01])
    np.testing.assert_allclose(strokes[1].times, [0.015, 0.02])
    np.testing.assert_array_equal(strokes[0].pressure, [1, 1, 1])


def test_force_without_a_range_is_scaled_by_the_largest_in_the_file() -> None:
    strokes = read_inkml(
        ink(
            '<traceFormat><channel name="X"/><channel name="Y"/><channel name="F"/></traceFormat>'
            "<trace>0 0 100, 1 1 400</trace><trace>0 0 800</trace>"
        )
    )
    np.testing.assert_allclose(strokes[0].pressure, [0.125, 0.5])
    np.testing.assert_allclose(strokes[1].pressure, [1.0])


def test_time_offset_unknown_times_and_unknown_points() -> None:
    document = ink(
        '<traceFormat><channel name="X"/><channel name="Y"/><channel name="T"/></traceFormat>'
        '<trace timeOffset="1000">0 0 0, 1 1 ?, ? 2 20, 3 3 30</trace>'
    )
    (stroke,) = read_inkml(document)
    np.testing.assert_array_equal(stroke.points, [[0, 0], [1, 1], [3, 3]])
    np.testing.assert_allclose(stroke.times, [1.0, 1.01, 1.03])


def test_intermittent_channels_may_be_left_off() -> None:
    document = ink(
        '<traceFormat><channel name="X"/><channel name="Y"/><intermittentChannels>'
        '<channel name="F" max="10"/></intermittentChannels></traceFormat>'
        "<trace>0 0 5, 1 1, 2 2 10</trace>"
    )
    (stroke,) = read_inkml(document)
    np.testing.assert_allclose(stroke.pressure, [0.5, 0.75, 1.0])


def test_pen_up_traces_are_skipped_and_continuations_joined() -> None:
    document = ink(
        XY + '<trace type="penUp">9 9</trace><trace xml:id="a" continuation="begin">0 0</trace>'
        '<trace xml:id="b" continuation="middle" priorRef="#a">1 1</trace>'
        '<trace continuation="end" priorRef="#b">2 2</trace><trace>7 7</trace>'
    )
    strokes = read_inkml(document)
    assert [len(s) for s in strokes] == [3, 1]


def test_unnamespaced_ink_is_read_leniently(tmp_path: Path) -> None:
    path = tmp_path / "plain.inkml"
    path.write_text("<ink><trace>1 2, 3 4</trace></ink>")
    assert len(read_inkml(path)[0]) == 2
    assert len(read_inkml(str(path))[0]) == 2


# ---------------------------------------------------------------- errors


def test_broken_xml_names_file_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "broken.inkml"
    path.write_text(f"<ink {NS}>\n<trace>1 2</trace>\n<trace>3 4</ink>\n")
    with pytest.raises(UnusableInput) as caught:
        read_inkml(path)
    message = str(caught.value)
    assert str(path) in message and "line 3" in message and "\n" not in message


@pytest.mark.parametrize(
    ("document", "words"),
    [
        (ink(""), "no traces"),
        (ink("<trace> </trace>"), "no traces"),
        (b"<svg/>", "not an InkML"),
        (ink("<trace>1 NaN</trace>"), "unexpected"),
        (ink("<trace>1 1e999</trace>"), "non-finite"),
        (ink('<traceFormat><channel name="X"/></traceFormat><trace>1</trace>'), "no X and Y"),
        (ink('<trace contextRef="#nowhere">1 2</trace>'), "names nothing"),
        (ink('<trace contextRef="other.inkml#c">1 2</trace>'), "external"),
        (ink("<trace>1 2 3</trace>"), "more values"),
    ],
)
def test_unusable_documents(document: bytes, words: str) -> None:
    with pytest.raises(UnusableInput) as caught:
        read_inkml(document)
    assert words in str(caught.value)
    assert "\n" not in str(caught.value)


def test_missing_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(UnusableInput, match=r"nothing\.inkml: no such file"):
        read_inkml(tmp_path / "nothing.inkml")


# ---------------------------------------------------------------- writing


@st.composite
def stroke_lists(draw: st.DrawFn) -> list[Stroke]:
    strokes = []
    t = draw(st.floats(0, 1e5, allow_nan=False))
    for _ in range(draw(st.integers(1, 6))):
        n = draw(st.integers(1, 50))
        coordinate = st.floats(-3000, 3000, allow_nan=False)
        points = np.array(draw(st.lists(st.tuples(coordinate, coordinate), min_size=n, max_size=n)))
        steps = np.array(draw(st.lists(st.floats(0, 0.05), min_size=n, max_size=n)))
        times = t + np.cumsum(steps)
        t = float(times[-1]) + draw(st.floats(0, 2))
        pressure = np.array(draw(st.lists(st.floats(0, 1), min_size=n, max_size=n)))
        strokes.append(Stroke(points, times, pressure))
    return strokes


@settings(max_examples=60, deadline=None)
@given(stroke_lists(), st.sampled_from(["explicit", "difference"]))
def test_write_then_read_keeps_points_times_and_pressure(
    strokes: list[Stroke], encoding: str
) -> None:
    buffer = io.BytesIO()
    write_inkml(strokes, buffer, encoding=encoding)  # type: ignore[arg-type]
    back = read_inkml(buffer.getvalue())
    assert len(back) == len(strokes)
    origin = strokes[0].times[0]
    for original, read in zip(strokes, back, strict=True):
        np.testing.assert_allclose(read.points, original.points, atol=0.005 + 1e-9)
        np.testing.assert_allclose(read.times, original.times - origin, atol=1e-6)
        np.testing.assert_allclose(read.pressure, original.pressure, atol=5e-5 + 1e-9)


def test_write_to_a_path_and_to_text(tmp_path: Path) -> None:
    stroke = Stroke.from_points([[1.25, 2.5], [3, 4]])
    path = tmp_path / "out.inkml"
    write_inkml([stroke], path)
    text = io.StringIO()
    write_inkml([stroke], text)
    assert path.read_text() == text.getvalue()
    assert "1.25 2.5 0 1, 3 4 5 1" in text.getvalue()


def test_writing_nothing_or_nan_is_refused() -> None:
    with pytest.raises(UnusableInput):
        write_inkml([], io.StringIO())
    with pytest.raises(UnusableInput):
        write_inkml([Stroke.from_points([[float("nan"), 0]])], io.StringIO())


def make_recording() -> Recording:
    ranges = AxisRanges(0, 15200, 0, 9500, 2047, width_mm=152.0, height_mm=95.0)
    frames = []
    t = 100.0
    for stroke in range(3):
        for i in range(5):
            frames.append(RawPenFrame(t, 1000 * stroke + i, 500 + i, 0, False, True))
            t += 0.005
        for i in range(10):
            frames.append(
                RawPenFrame(t, 1000 * stroke + 10 * i, 600 + 7 * i, 100 * i + 1, True, True)
            )
            t += 0.005
    frames.append(RawPenFrame(t, 0, 0, 0, False, False))
    return Recording("Test Tablet <pen>", 0x056A, 0x0314, ranges, tuple(frames))


@pytest.mark.parametrize("encoding", ["explicit", "difference"])
def test_device_recording_is_written_in_device_units_with_ranges(encoding: str) -> None:
    recording = make_recording()
    buffer = io.BytesIO()
    write_device_inkml(recording, buffer, encoding=encoding)  # type: ignore[arg-type]
    text = buffer.getvalue().decode()
    assert 'name="X" type="integer" units="dev" min="0" max="15200"' in text
    assert 'name="Y" type="integer" units="dev" min="0" max="9500"' in text
    assert "Test Tablet &lt;pen&gt;" in text and "056a:0314" in text
    strokes = read_inkml(buffer.getvalue())
    runs = pen_down_runs(recording)
    assert len(strokes) == len(runs) == 3
    for stroke, run in zip(strokes, runs, strict=True):
        np.testing.assert_array_equal(stroke.points, [[f.x, f.y] for f in run])
        np.testing.assert_allclose(stroke.times, [f.time - 100.0 for f in run], atol=1e-6)
        np.testing.assert_allclose(stroke.pressure, [f.pressure / 2047 for f in run], atol=1e-4)


def test_device_recording_without_a_touch_is_refused() -> None:
    recording = make_recording()
    hovering = Recording(
        "x", 0, 0, recording.ranges, tuple(f for f in recording.frames if not f.tip_down)
    )
    with pytest.raises(UnusableInput, match="never touched"):
        write_device_inkml(hovering, io.StringIO())


# ---------------------------------------------------------------- robustness

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_mangled_documents_are_read_or_refused_in_one_line(data: st.DataObject) -> None:
    original = (EXAMPLES / "scribble.inkml").read_bytes()
    mangled = bytearray(original)
    for _ in range(data.draw(st.integers(1, 6))):
        position = data.draw(st.integers(0, len(mangled) - 1))
        action = data.draw(st.sampled_from(["replace", "delete", "insert"]))
        byte = data.draw(st.sampled_from(list(b"0123456789-'\"!,.#?*TF <>/=e x")))
        if action == "replace":
            mangled[position] = byte
        elif action == "delete":
            del mangled[position]
        else:
            mangled.insert(position, byte)
    try:
        strokes = read_inkml(bytes(mangled))
    except UnusableInput as error:
        assert "\n" not in str(error)
        return
    for stroke in strokes:
        assert stroke.points.shape == (len(stroke), 2) and len(stroke) >= 1
        assert np.isfinite(stroke.points).all() and np.isfinite(stroke.times).all()
        assert np.all(np.diff(stroke.times) >= 0)
        assert np.all((stroke.pressure >= 0) & (stroke.pressure <= 1))


def test_absurdly_deep_trace_groups_are_refused() -> None:
    depth = 500
    document = ink("<traceGroup>" * depth + "<trace>1 2</trace>" + "</traceGroup>" * depth)
    with pytest.raises(UnusableInput, match="nest deeper"):
        read_inkml(document)


def test_reference_cycles_are_refused() -> None:
    document = ink(
        '<definitions><context xml:id="a" contextRef="#b"/><context xml:id="b" contextRef="#a"/>'
        '</definitions><trace contextRef="#a">1 2</trace>'
    )
    with pytest.raises(UnusableInput, match="cycle"):
        read_inkml(document)


def test_a_document_in_the_style_microsoft_office_writes() -> None:
    # Prefixed namespace, integer channels with declared maxima, "dev" time units,
    # differences throughout and a timeOffset per trace.
    document = b"""<inkml:ink xmlns:inkml="http://www.w3.org/2003/InkML">
      <inkml:definitions>
        <inkml:context xml:id="ctx0">
          <inkml:inkSource xml:id="inkSrc0">
            <inkml:traceFormat>
              <inkml:channel name="X" type="integer" max="32767" units="cm"/>
              <inkml:channel name="Y" type="integer" max="32767" units="cm"/>
              <inkml:channel name="F" type="integer" max="32767" units="dev"/>
              <inkml:channel name="T" type="integer" max="2.14748E9" units="dev"/>
            </inkml:traceFormat>
            <inkml:channelProperties>
              <inkml:channelProperty channel="X" name="resolution" value="1000" units="1/cm"/>
            </inkml:channelProperties>
          </inkml:inkSource>
          <inkml:timestamp xml:id="ts0" timeString="2024-01-01T10:00:00Z"/>
        </inkml:context>
        <inkml:brush xml:id="br0"/>
      </inkml:definitions>
      <inkml:trace contextRef="#ctx0" brushRef="#br0" timeOffset="20"
        >1000 2000 16384 0,'10'-5'0'8,10-5 0 8</inkml:trace>
    </inkml:ink>"""
    (stroke,) = read_inkml(document)
    np.testing.assert_array_equal(stroke.points, [[1000, 2000], [1010, 1995], [1020, 1990]])
    np.testing.assert_allclose(stroke.times, [0.02, 0.028, 0.036])
    np.testing.assert_allclose(stroke.pressure, [0.5, 0.5, 0.5], atol=1e-4)


def test_device_units_are_mapped_onto_a_surface_when_asked() -> None:
    buffer = io.BytesIO()
    write_device_inkml(make_recording(), buffer)
    raw = read_inkml(buffer.getvalue())
    mapped = read_inkml(buffer.getvalue(), surface=(1920, 1080))
    # 152 x 95 mm on 1920 x 1080: height-bound, 1728 px wide, 96 px margins.
    for before, after in zip(raw, mapped, strict=True):
        np.testing.assert_allclose(after.points[:, 0], 96 + before.points[:, 0] / 15200 * 1728)
        np.testing.assert_allclose(after.points[:, 1], before.points[:, 1] / 9500 * 1080)
        np.testing.assert_array_equal(after.times, before.times)
    # Coordinates not in device units stay as written.
    (plain,) = read_inkml(ink("<trace>5000 7000</trace>"), surface=(1920, 1080))
    np.testing.assert_array_equal(plain.points, [[5000, 7000]])
