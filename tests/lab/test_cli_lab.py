"""The lab commands: every example config validates, bad configs exit 2 without a traceback,
and a quick UCS runs end to end from the command line."""

import json
from pathlib import Path

import pytest

from jointlab.config import load_config
from jointlab.lab.closure.run import ClosureConfig
from jointlab.lab.platen.biaxial import BiaxialConfig
from jointlab.lab.platen.brazilian import BrazilianConfig
from jointlab.lab.platen.tension import TensionConfig
from jointlab.lab.platen.ucs import UCSConfig
from jointlab.lab.shear.config import ShearConfig

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
MODELS = {
    "ucs": UCSConfig,
    "brazilian": BrazilianConfig,
    "tension": TensionConfig,
    "biaxial": BiaxialConfig,
    "closure": ClosureConfig,
    "shear": ShearConfig,
}


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_examples_validate(path):
    kind = next(k for k in MODELS if k in path.stem)
    cfg = load_config(path, MODELS[kind])
    assert cfg.specimen.r_min < cfg.specimen.r_max


def test_bad_config_exits_2(tmp_path, cli):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        (EXAMPLES / "ucs_quick.toml").read_text().replace("pb_fa = 30", "pb_fa = 30\npb_tenn = 1")
    )
    code, out, err = cli(["ucs", str(bad), "--out", str(tmp_path / "o")])
    assert code == 2 and "Traceback" not in out + err
    assert "material.pb_tenn" in err
    neg = tmp_path / "neg.toml"
    neg.write_text((EXAMPLES / "ucs_quick.toml").read_text().replace('"4 MPa"', '"-4 MPa"'))
    code, _, err = cli(["ucs", str(neg), "--out", str(tmp_path / "o2")])
    assert code == 2 and "pb_ten" in err


def test_quick_ucs_from_the_command_line(tmp_path, cli):
    out = tmp_path / "run"
    code, text, err = cli(["ucs", str(EXAMPLES / "ucs_quick.toml"), "--out", str(out), "--quiet"])
    assert code == 0, err
    assert "ucs_pa:" in text and "report:" in text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ucs_pa"] > 0
    # A second run into the same folder is refused unless --overwrite.
    code, _, err = cli(["ucs", str(EXAMPLES / "ucs_quick.toml"), "--out", str(out)])
    assert code == 2 and "Traceback" not in err
