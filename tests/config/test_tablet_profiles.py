"""Every tablet profile under config/tablets: valid, unique, generated from the facts,
and true to its recording."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from drivers.hid.parser_names import DESCRIPTOR_PARSER_NAMES, PARSER_NAMES
from drivers.hid.parsers import DESCRIPTOR_PARSERS, PARSERS, build_parser
from drivers.hid.profiles import (
    PROFILE_DIRECTORY,
    ProfileError,
    known_tablets,
    load_profile,
    load_profiles,
)
from drivers.hidrecorder import parse_hid_recording

PROFILES = load_profiles()


REPO = Path(__file__).resolve().parents[2]


def test_there_are_profiles_for_every_parser_family() -> None:
    parsers = {profile.parser for profile in PROFILES}
    assert set(PARSERS) <= parsers
    assert len(PROFILES) == len(list(PROFILE_DIRECTORY.glob("*/*.toml")))


def test_at_least_200_tablets_from_at_least_4_vendors() -> None:
    tablets = known_tablets()
    assert len(tablets) >= 200
    assert len({tablet.vendor_id for tablet in tablets}) >= 4
    assert all(tablet.source for tablet in tablets)
    assert len({(t.vendor_id, t.product_id) for t in tablets}) == len(tablets)


def test_the_profiles_are_what_the_fact_tables_generate() -> None:
    """A profile is edited in tools/tablet_facts, never by hand: the files match the tables."""
    check = subprocess.run(
        [sys.executable, str(REPO / "tools" / "generate_tablet_profiles.py"), "--check"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert check.returncode == 0, check.stdout + check.stderr


@pytest.mark.parametrize("profile", PROFILES, ids=lambda p: Path(p.path).stem)
def test_profile_is_sound(profile) -> None:  # type: ignore[no-untyped-def]
    assert profile.parser in PARSERS
    if profile.parser not in DESCRIPTOR_PARSERS:
        parser = build_parser(profile.parser, ranges=profile.ranges)
        assert set(profile.report_ids) <= parser.report_ids
    assert profile.report_length >= 7
    assert 0 < profile.max_x < 1 << 24 and 0 < profile.max_y < 1 << 24
    # Millimetres and units agree on the aspect ratio within 5 %.
    assert profile.max_x / profile.max_y == pytest.approx(
        profile.width_mm / profile.height_mm, rel=0.05
    )
    assert profile.vendor == Path(profile.path).parent.name
    # A plausible resolution (tablets are 20..200 lines per mm; 5080 lpi is 200).
    assert 20 <= profile.max_x / profile.width_mm <= 400
    assert 20 <= profile.max_y / profile.height_mm <= 400
    # A plausible size: a PenStation's palm-sized pad to a 32-inch pen display.
    assert 50 <= profile.width_mm <= 720 and 30 <= profile.height_mm <= 420
    assert profile.pressure_max in (255, 511, 1023, 2047, 4095, 8191, 16383, 32767)


#: Vendor folder -> the USB vendor ids its tablets may carry (Gaomon tablets
#: use Huion's id; XP-Pen and Ugee share one).
VENDOR_IDS = {
    "wacom": {0x056A},
    "huion": {0x256C},
    "gaomon": {0x256C},
    "xp-pen": {0x28BD},
    "ugee": {0x28BD},
    "uc-logic": {0x5543},
    "veikk": {0x2FEB},
}
#: Words of a profile's name that also name its vendor folder.
VENDOR_WORDS = {"xp-pen": "xp-pen", "uc-logic": "uc-logic"}


def words(text: str) -> set[str]:
    return set(re.findall(r"[a-z0-9]+", text.lower()))


@pytest.mark.parametrize("profile", PROFILES, ids=lambda p: Path(p.path).stem)
def test_profile_folder_and_file_name_match_its_contents(profile) -> None:  # type: ignore[no-untyped-def]
    """``<vendor>/<model>.toml``: the folder is the vendor of the id, the file the model named."""
    path = Path(profile.path)
    assert path.parent.name in VENDOR_IDS, f"{path}: unknown vendor folder"
    assert profile.vendor_id in VENDOR_IDS[path.parent.name], (
        f"{path}: vendor id {profile.vendor_id:04x} is not a {path.parent.name} id"
    )
    vendor_word = VENDOR_WORDS.get(path.parent.name, path.parent.name)
    assert vendor_word in profile.name.lower(), f"{path}: the name does not say {vendor_word}"
    assert re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)*", path.stem), f"{path}: not a lowercase-dash name"
    missing = words(path.stem.replace("-", " ")) - words(profile.name)
    assert not missing, f"{path}: the file name says {sorted(missing)}, the name does not"


def test_no_two_profiles_claim_one_device() -> None:
    keys = [profile.key for profile in PROFILES]
    assert len(keys) == len(set(keys))


def test_recorded_profiles_decode_their_recordings(device_data: Path) -> None:
    recorded = [profile for profile in PROFILES if profile.verified == "recording"]
    assert len(recorded) == 3
    for profile in recorded:
        matches = [
            path
            for path in (device_data / "hid").glob("*.hid")
            if f"{profile.vendor_id:04x}_{profile.product_id:04x}" in path.stem.lower()
        ]
        assert matches, profile.name
        with matches[0].open() as handle:
            interface = next(
                i for i in parse_hid_recording(handle) if i.usb_interface == profile.interface
            )
        parser = build_parser(profile.parser, ranges=profile.ranges)
        lengths = {len(r) for _, r in interface.reports if r[0] in profile.report_ids}
        assert profile.report_length in lengths
        frames = [f for t, r in interface.reports if (f := parser.decode(r, t)) is not None]
        assert sum(f.tip_down for f in frames) > 100
        assert max(f.x for f in frames) <= profile.max_x
        assert max(f.y for f in frames) <= profile.max_y
        assert max(f.pressure for f in frames) <= profile.pressure_max


def write(tmp_path: Path, text: str, name: str = "wacom/thing.toml") -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


GOOD = """
name = "Thing"
vendor_id = 0x056a
product_id = 0x1234
interface = 0
report_length = 10
parser = "wacom-bamboo"
report_ids = [2]
max_x = 1000
max_y = 500
width_mm = 100.0
height_mm = 50.0
pressure_max = 1023
init_feature_reports = ["0202"]
"""


def test_a_good_profile_loads(tmp_path: Path) -> None:
    profile = load_profile(write(tmp_path, GOOD))
    assert profile.init_feature_reports == (b"\x02\x02",) and profile.vendor == "wacom"


@pytest.mark.parametrize(
    ("change", "key"),
    [
        (('parser = "wacom-bamboo"', 'parser = "nope"'), "parser"),
        (("max_x = 1000", "max_x = 0"), "max_x"),
        (("vendor_id = 0x056a", "vendor_id = 0x10000"), "vendor_id"),
        (("width_mm = 100.0", 'width_mm = "wide"'), "width_mm"),
        (
            ('init_feature_reports = ["0202"]', 'init_feature_reports = ["02x"]'),
            "init_feature_reports",
        ),
        (("report_ids = [2]", "report_ids = []"), "report_ids"),
        (("pressure_max = 1023", "pressure_max = 1023\ncolour = 1"), "colour"),
        (('name = "Thing"', ""), "name"),
    ],
)
def test_bad_profiles_name_the_key(tmp_path: Path, change: tuple[str, str], key: str) -> None:
    with pytest.raises(ProfileError, match=key):
        load_profile(write(tmp_path, GOOD.replace(*change)))


def test_the_profiles_check_the_same_parser_names_the_registry_builds() -> None:
    assert tuple(PARSERS) == PARSER_NAMES
    assert tuple(DESCRIPTOR_PARSERS) == DESCRIPTOR_PARSER_NAMES
    assert all(PARSERS[name] is None for name in DESCRIPTOR_PARSER_NAMES)


def test_loading_profiles_does_not_import_the_parsers(tmp_path: Path) -> None:
    path = write(tmp_path, GOOD)
    code = (
        "import sys; from pathlib import Path; from drivers.hid.profiles import load_profile;"
        f" load_profile(Path({str(path)!r})); print('drivers.hid.parsers' in sys.modules)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, check=True
    )
    assert result.stdout.strip() == "False"


def test_two_profiles_for_one_device_are_refused(tmp_path: Path) -> None:
    write(tmp_path, GOOD, "wacom/a.toml")
    write(tmp_path, GOOD, "wacom/b.toml")
    with pytest.raises(ProfileError, match="already claimed"):
        load_profiles(tmp_path)
