"""The lab commands: every example config validates, bad configs exit 2 without a traceback,
and a quick UCS runs end to end from the command line."""

import json
from pathlib import Path

import pytest

from jointlab.cli import main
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


def run(argv, capsys):
    try:
        main(argv)
        code = 0
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else 1
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_examples_validate(path):
    kind = next(k for k in MODELS if k in path.stem)
    cfg = load_config(path, MODELS[kind])
    assert cfg.specimen.r_min < cfg.specimen.r_max


def test_bad_config_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        (EXAMPLES / "ucs_quick.toml").read_text().replace("pb_fa = 30", "pb_fa = 30\npb_tenn = 1")
    )
    code, out, err = run(["ucs", str(bad), "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and "Traceback" not in out + err
    assert "material.pb_tenn" in err
    neg = tmp_path / "neg.toml"
    neg.write_text((EXAMPLES / "ucs_quick.toml").read_text().replace('"4 MPa"', '"-4 MPa"'))
    code, _, err = run(["ucs", str(neg), "--out", str(tmp_path / "o2")], capsys)
    assert code == 2 and "pb_ten" in err


def test_quick_ucs_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "run"
    code, text, err = run(
        ["ucs", str(EXAMPLES / "ucs_quick.toml"), "--out", str(out), "--quiet"], capsys
    )
    assert code == 0, err
    assert "ucs_pa:" in text and "report:" in text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ucs_pa"] > 0
    # A second run into the same folder is refused unless --overwrite.
    code, _, err = run(["ucs", str(EXAMPLES / "ucs_quick.toml"), "--out", str(out)], capsys)
    assert code == 2 and "Traceback" not in err
