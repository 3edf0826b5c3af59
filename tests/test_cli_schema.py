"""`jointlab schema TEST`: the JSON schema an editor checks a TOML config against accepts every
example as the config models do (unit strings included) and rejects what they reject."""

import json
import tomllib
from pathlib import Path

import jsonschema
import pytest

from jointlab.commands.schema import CONFIGS, config_schema

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def kind_of(path: Path) -> str:
    return next(k for k in CONFIGS if k in path.stem)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_every_example_meets_its_schema(path):
    data = tomllib.loads(path.read_text())
    jsonschema.Draft202012Validator(config_schema(kind_of(path))).validate(data)


def test_the_schema_rejects_what_the_config_rejects():
    validator = jsonschema.Draft202012Validator(config_schema("shear"))
    data = tomllib.loads((EXAMPLES / "mortar34mpa_planar_shear.toml").read_text())
    assert validator.is_valid(data)
    typo = {**data, "normal": {**data["normal"], "stres": "1 MPa"}}
    assert not validator.is_valid(typo)  # unknown keys, as the strict models
    negative = {**data, "normal": {**data["normal"], "stress": -1e6}}
    assert not validator.is_valid(negative)  # the bound on the number (sigma_n > 0)
    worded = {**data, "normal": {**data["normal"], "stress": "one MPa"}}
    assert not validator.is_valid(worded)  # a quantity string starts with its number
    assert validator.is_valid({**data, "normal": {**data["normal"], "stress": "1.5e6 Pa"}})


def test_command_prints_the_schema_and_refuses_an_unknown_test(tmp_path, cli):
    code, out, _ = cli(["schema", "ucs"])
    assert code == 0 and json.loads(out)["title"] == "jointlab ucs config"
    code, out, _ = cli(["schema", "closure", "--out", str(tmp_path / "closure.json")])
    assert code == 0 and json.loads((tmp_path / "closure.json").read_text())["properties"]
    code, _, err = cli(["schema", "triaxial"])
    assert code == 2 and "unknown test 'triaxial'" in err and len(err.strip().splitlines()) == 1
    code, _, err = cli(["schema", "ucs", "--out", str(tmp_path / "no" / "x.json")])
    assert code == 2 and "--out" in err and "Traceback" not in err
