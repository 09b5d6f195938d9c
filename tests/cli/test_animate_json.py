"""``animate --json`` writes with msgspec: the same values ``json.dumps`` would write, one line."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from kiosk.cli import main
from kiosk.cli.animate import load_with_body, to_json_line
from tests.conftest import REPO

CAT = REPO / "examples" / "cat.inkml"


@pytest.mark.parametrize("doodle", ["walk", "gallop"])
def test_the_json_holds_exactly_the_animations_numbers(
    doodle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = REPO / "examples" / f"{doodle}.inkml"
    assert main(["animate", str(CAT), str(path), "--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    data = json.loads(out)
    args = argparse.Namespace(
        cat=str(CAT), doodle=str(path), fps=60.0, speed=1.0, config=None, species=None, mix=None
    )
    character, animation, _ = load_with_body(args)
    assert len(data["frames"]) == len(animation.frames)
    for frame, pose in zip(data["frames"], animation.frames, strict=True):
        # Floats come back bit for bit: the shortest text that reads back as the same double.
        joints = np.array(list(frame["joints"].values()))
        assert np.array_equal(joints, pose.joints)
    reference = json.loads(json.dumps(animation.to_json(list(character.bones))))
    assert {k: data[k] for k in reference} == reference


def test_numpy_scalars_and_arrays_are_written_as_numbers() -> None:
    line = to_json_line({"a": np.float32(0.5), "b": np.arange(3), "c": np.bool_(True)})
    assert json.loads(line) == {"a": 0.5, "b": [0, 1, 2], "c": True}
    with pytest.raises(TypeError):
        to_json_line({"a": object()})
