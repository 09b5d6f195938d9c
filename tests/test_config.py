"""The configuration loader: layers, validation naming the key, and config/default.toml."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivers.schema import field_docs
from kiosk.config import SECTIONS, KioskConfig, default_toml, load_config, system_config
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


def test_default_toml_file_matches_the_schema() -> None:
    path = REPO / "config" / "default.toml"
    text = path.read_text(encoding="utf-8")
    assert text == default_toml(), "regenerate: python -m kiosk.config --write-defaults"
    table = tomllib.loads(text)
    defaults = KioskConfig()
    assert tuple(table) == SECTIONS
    for name in SECTIONS:
        section = getattr(defaults, name)
        fields = field_docs(type(section))
        assert list(table[name]) == [f.name for f in fields], name  # every field, in order
        for f in fields:
            value = table[name][f.name]
            expected = getattr(section, f.name)
            assert (tuple(value) if isinstance(value, list) else value) == expected
            assert f.description, f"{name}.{f.name} has no description"
            assert f"# {f.description}" in text
    # The documented file loads as the defaults.
    assert load_config(path, system_path=NO_SYSTEM) == defaults


def test_defaults_can_be_regenerated(tmp_path: Path) -> None:
    printed = subprocess.run(
        [sys.executable, "-m", "kiosk.config"],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=REPO,
        env={**os.environ, "PYTHONPATH": str(REPO)},
    )
    assert printed.returncode == 0, printed.stderr
    assert printed.stdout == default_toml()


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


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("[sketch]\nspine_fractions = []\n", "sketch.spine_fractions"),
        ("[sketch]\nspine_fractions = [inf, 0.5]\n", "sketch.spine_fractions[0]"),
        ("[sketch]\nspine_fractions = [5, -3]\n", "sketch.spine_fractions[0]"),
        ("[sketch]\nspine_fractions = [0.6, 0.3]\n", "sketch.spine_fractions[1]"),
        ("[sketch]\nspine_fractions = [nan, 0.5]\n", "sketch.spine_fractions[0]"),
        ("[sketch]\ntail_fractions = [0.5]\n", "sketch.tail_fractions"),
        (
            "[sketch]\ntail_fractions = [" + ", ".join(["0.5"] * 1000) + "]\n",
            "sketch.tail_fractions",
        ),
        ("[doodle]\ncontrollers = []\n", "doodle.controllers"),
        ("[doodle]\ncontrollers = ['walk', 'trot', 'walk']\n", "doodle.controllers[2]"),
        ("[lockdown]\npin = '١٢٣٤'\n", "lockdown.pin"),  # Arabic-Indic digits
        ("[lockdown]\npin = '²²²²'\n", "lockdown.pin"),
        ("[lockdown]\npin = '123'\n", "lockdown.pin"),
        ("[input]\npreference = []\n", "input.preference"),
        ("[input]\npreference = ['mouse', 'evdev', 'mouse']\n", "input.preference[2]"),
        ("[input]\nserial_ports = ['']\n", "input.serial_ports[0]"),
        ("[gallery]\nkeep_failed_visits = 'sometimes'\n", "gallery.keep_failed_visits"),
    ],
)
def test_values_without_meaning_name_the_key(tmp_path: Path, text: str, key: str) -> None:
    path = write(tmp_path, "bad.toml", text)
    with pytest.raises(ConfigError) as caught:
        load_config(path, system_path=NO_SYSTEM)
    message = str(caught.value)
    assert f"{key}:" in message or f"{key} " in message, message
    assert str(path) in message and "\n" not in message


def test_a_good_pin_and_good_fractions_pass(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "good.toml",
        "[lockdown]\npin = '0042'\n[sketch]\nspine_fractions = [0.25, 0.6]\n"
        "[doodle]\ncontrollers = ['walk']\n[input]\npreference = ['mouse']\n",
    )
    config = load_config(path, system_path=NO_SYSTEM)
    assert config.lockdown.pin == "0042" and config.sketch.spine_fractions == (0.25, 0.6)
    assert config.doodle.controllers == ("walk",) and config.input.preference == ("mouse",)


def test_what_the_settings_name_on_disk_is_checked_at_start(tmp_path: Path) -> None:
    regular = write(tmp_path, "ttyUSB0", "not a port")

    def refused(overrides: dict[str, object]) -> str:
        with pytest.raises(ConfigError) as caught:
            load_config(overrides=overrides, system_path=NO_SYSTEM)
        return str(caught.value)

    assert "input.serial_ports[1]" in refused({"input.serial_ports": ["/dev/null-x", str(regular)]})
    assert "input.source" in refused({"input.source": f"serial:{regular}"})
    message = refused({"input.source": "replay:/nonexistent"})
    assert "input.source" in message and "no such file" in message
    assert "input.source" in refused({"input.source": f"replay:{tmp_path}"})
    assert "gallery.directory" in refused({"gallery.directory": str(regular)})
    assert "gallery.directory" in refused({"gallery.directory": str(regular / "sub")})
    # /proc takes no new files, not even from root.
    assert "gallery.directory" in refused({"gallery.directory": "/proc/motion-doodles"})
    # A port that is not plugged in yet, an existing replay file and a folder to be made are fine.
    drawing = write(tmp_path, "cat.inkml", "<ink/>")
    config = load_config(
        overrides={
            "input.serial_ports": ["/dev/ttyUSB-not-yet"],
            "input.source": f"replay:{drawing}",
            "gallery.directory": str(tmp_path / "new" / "gallery"),
        },
        system_path=NO_SYSTEM,
    )
    assert config.gallery.directory.endswith("gallery")
    # A gallery that keeps nothing need not be writable.
    load_config(
        overrides={"gallery.directory": str(regular), "gallery.enabled": False},
        system_path=NO_SYSTEM,
        check_paths=False,
    )


def test_deeply_nested_toml_is_one_line(tmp_path: Path) -> None:
    path = write(tmp_path, "deep.toml", "x = " + "[" * 100_000 + "]" * 100_000 + "\n")
    with pytest.raises(ConfigError) as caught:
        load_config(path, system_path=NO_SYSTEM)
    assert "deep.toml" in str(caught.value) and "\n" not in str(caught.value)


def test_a_fifo_is_not_read(tmp_path: Path) -> None:
    fifo = tmp_path / "config.toml"
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match="not a regular file"):
        load_config(fifo, system_path=NO_SYSTEM)


def test_the_service_reads_the_system_file_from_its_credentials(tmp_path: Path) -> None:
    assert system_config({}) == Path("/etc/motion-doodles/config.toml")
    write(tmp_path, "config.toml", "[display]\nwidth = 1280\n")
    handed = system_config({"CREDENTIALS_DIRECTORY": str(tmp_path)})
    assert handed == tmp_path / "config.toml"
    assert load_config(system_path=handed).display.width == 1280


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("[sketch]\nspine_fractions = []\n", "sketch.spine_fractions"),
        ("[input]\nsource = 'replay:/nonexistent'\n", "input.source"),
        ("[lockdown]\npin = '١٢٣٤'\n", "lockdown.pin"),
    ],
)
def test_the_command_line_exits_2_naming_the_key(tmp_path: Path, text: str, key: str) -> None:
    path = write(tmp_path, "bad.toml", text)
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "SDL_AUDIODRIVER": "dummy"}
    result = subprocess.run(
        [sys.executable, "-m", "kiosk", "run", "--headless", "--config", str(path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert result.returncode == 2, result.stderr
    assert key in result.stderr and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr


def test_the_install_keeps_the_configuration_private() -> None:
    readme = (REPO / "systemd" / "README.md").read_text(encoding="utf-8")
    assert "install -m 0600 config/default.toml /etc/motion-doodles/config.toml" in readme
    assert "install -d -m 0700 /etc/motion-doodles" in readme
    for unit in ("motion-doodles.service", "motion-doodles-cage.service"):
        text = (REPO / "systemd" / unit).read_text(encoding="utf-8")
        assert "\nLoadCredential=config.toml:/etc/motion-doodles/config.toml\n" in text, unit
