"""The configuration loader: layers, validation naming the key, and config/default.toml."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.config import KioskConfig, default_toml, load_config
from kiosk.settings import ConfigError

REPO = Path(__file__).resolve().parents[1]
NO_SYSTEM = Path("/nonexistent/motion-doodles/config.toml")


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_defaults_without_files() -> None:
    assert load_config(system_path=NO_SYSTEM) == KioskConfig()


def test_layers_later_wins(tmp_path: Path) -> None:
    system = write(tmp_path, "system.toml", "[display]\nwidth = 1280\nheight = 800\n")
    mine = write(tmp_path, "mine.toml", "[display]\nwidth = 1024\n[idle]\ncountdown = 5\n")
    config = load_config(mine, {"display.height": 600}, system_path=system)
    assert config.display.width == 1024  # --config over the system file
    assert config.display.height == 600  # flags over everything
    assert config.idle.countdown == 5.0 and isinstance(config.idle.countdown, float)
    assert config.display.language == "en"  # untouched default
    nested = load_config(overrides={"display": {"language": "de"}}, system_path=system)
    assert nested.display.language == "de" and nested.display.width == 1280


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("[display]\nwidht = 3\n", "display.widht"),
        ("[screen]\nwidth = 3\n", "[screen]"),
        ("[display]\nwidth = 'wide'\n", "display.width"),
        ("[display]\nwidth = 10\n", "display.width"),
        ("[display]\nfullscreen = 1\n", "display.fullscreen"),
        ("[display]\nlanguage = 'xx'\n", "display.language"),
        ("[doodle]\nground_tolerance = 2.0\n", "doodle.ground_tolerance"),
        ("[idle]\ncountdown = nan\n", "idle.countdown"),
        ("[tablet]\narea = [0.5, 0, 0.2, 1]\n", "tablet.area"),
        ("[tablet]\narea = [0, 0, 1]\n", "tablet.area"),
        ("[tablet]\nrotation = 45\n", "tablet.rotation"),
        ("[lockdown]\npin = '12a4'\n", "lockdown.pin"),
        ("[input]\nsource = 'bluetooth'\n", "input.source"),
        ("[input]\npreference = ['mouse', 'telepathy']\n", "input.preference[1]"),
        ("[gallery]\nkeep_last = -1\n", "gallery.keep_last"),
        ("display = 3\n", "[display]"),
    ],
)
def test_errors_name_the_key(tmp_path: Path, text: str, key: str) -> None:
    path = write(tmp_path, "bad.toml", text)
    with pytest.raises(ConfigError) as caught:
        load_config(path, system_path=NO_SYSTEM)
    assert key in str(caught.value)
    assert "\n" not in str(caught.value)
    assert caught.value.exit_code == 2


def test_broken_toml_names_the_file(tmp_path: Path) -> None:
    path = write(tmp_path, "broken.toml", "[display\nwidth = 3\n")
    with pytest.raises(ConfigError, match=r"broken\.toml.*not valid TOML"):
        load_config(path, system_path=NO_SYSTEM)


def test_missing_config_file_is_an_error_but_missing_system_file_is_not(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such file"):
        load_config(tmp_path / "absent.toml", system_path=NO_SYSTEM)
    assert load_config(system_path=tmp_path / "absent.toml") == KioskConfig()


def test_bad_system_file_is_reported(tmp_path: Path) -> None:
    system = write(tmp_path, "system.toml", "[loop]\ntick_rate = 5\n")
    with pytest.raises(ConfigError, match=r"loop\.tick_rate"):
        load_config(system_path=system)


def test_bad_override_is_reported() -> None:
    with pytest.raises(ConfigError, match=r"section\.key"):
        load_config(overrides={"width": 3}, system_path=NO_SYSTEM)
    with pytest.raises(ConfigError, match=r"display\.width"):
        load_config(overrides={"display.width": True}, system_path=NO_SYSTEM)


def test_default_toml_file_matches_the_dataclasses() -> None:
    path = REPO / "kiosk" / "data" / "default.toml"
    text = path.read_text(encoding="utf-8")
    assert text == default_toml(), "regenerate: python -m kiosk.config --write-defaults"
    table = tomllib.loads(text)
    defaults = KioskConfig()
    sections = {f.name for f in dataclasses.fields(KioskConfig)}
    assert set(table) == sections
    for name in sections:
        section = getattr(defaults, name)
        names = {f.name for f in dataclasses.fields(section)}
        assert set(table[name]) == names, name  # every field, and nothing else
        for f in dataclasses.fields(section):
            value = table[name][f.name]
            expected = getattr(section, f.name)
            assert (tuple(value) if isinstance(value, list) else value) == expected
            assert f.metadata.get("doc"), f"{name}.{f.name} has no documentation"
            assert f"# {f.metadata['doc']}" in text
    # The documented file loads as the defaults.
    assert load_config(path, system_path=NO_SYSTEM) == defaults


@settings(max_examples=60, deadline=None)
@given(width=st.integers(-10_000, 20_000), countdown=st.floats(allow_nan=True))
def test_numbers_are_accepted_exactly_in_range(width: int, countdown: float) -> None:
    in_range = 320 <= width <= 7680 and 1.0 <= countdown <= 600.0
    overrides = {"display.width": width, "idle.countdown": countdown}
    if in_range:
        config = load_config(overrides=overrides, system_path=NO_SYSTEM)
        assert config.display.width == width and config.idle.countdown == countdown
    else:
        with pytest.raises(ConfigError, match=r"display\.width|idle\.countdown"):
            load_config(overrides=overrides, system_path=NO_SYSTEM)


def test_run_with_a_bad_configuration_exits_2_naming_the_key(tmp_path: Path) -> None:
    import os
    import subprocess
    import sys

    path = write(tmp_path, "bad.toml", "[idle]\ncountdown = 0\n")
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "SDL_AUDIODRIVER": "dummy"}
    result = subprocess.run(
        [sys.executable, "-m", "kiosk", "run", "--headless", "--config", str(path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert result.returncode == 2
    assert "idle.countdown" in result.stderr and "Traceback" not in result.stderr
