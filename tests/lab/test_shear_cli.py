"""`jointlab shear` and `jointlab resume`: bad input exits 2 with one message; a killed run
resumes to the history of an uninterrupted one."""

import copy
import json
import shutil

import pandas as pd
import pytest
import tomli_w
from shear_configs import BASE, BOXES, boxes

from jointlab.cli import main
from jointlab.lab.shear import run as shear_mod
from jointlab.lab.shear.config import ShearConfig
from jointlab.lab.shear.run import resume_shear, run_shear


def write(tmp_path, name="shear.toml", **sections):
    data = copy.deepcopy(BASE)
    for key, value in sections.items():
        data[key] = {**data.get(key, {}), **value} if isinstance(value, dict) else value
    path = tmp_path / name
    path.write_text(tomli_w.dumps(data))
    return path


def fails(capsys, argv) -> str:
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and len(err.splitlines()) <= 2, err
    return err


def test_normal_stress_must_be_positive(tmp_path, capsys):
    cfg = write(tmp_path, normal={"stress": "0 MPa"})
    err = fails(capsys, ["shear", str(cfg), "--out", str(tmp_path / "o")])
    assert "normal.stress" in err


def test_velocity_with_a_dynamic_inertial_number_is_refused(tmp_path, capsys):
    # I = v sqrt(rho / sigma) / 10 = 1 * sqrt(2650 / 1e6) / 10 = 5.1e-3 at 1 m/s: allowed with
    # a warning; 3 m/s gives 1.5e-2, above the 1e-2 limit.
    cfg = write(tmp_path, shearing={**BASE["shearing"], "velocity": "3 m/s"})
    err = fails(capsys, ["shear", str(cfg), "--out", str(tmp_path / "o")])
    assert "shearing.velocity" in err and "inertial number" in err
    # shearing.force = true lets it through.
    forced = ShearConfig.model_validate(
        {**copy.deepcopy(BASE), "shearing": {**BASE["shearing"], "velocity": 3, "force": True}}
    )
    assert forced.inertial_number() == pytest.approx(3 * (2650 / 1e6) ** 0.5 / 10)


def test_profile_file_that_does_not_parse(tmp_path, capsys):
    bad = tmp_path / "profile.csv"
    bad.write_text("x,y\n0,0\n1,banana\n")
    cfg = write(
        tmp_path,
        joint={**BASE["joint"], "profile": {"kind": "file", "path": "profile.csv", "unit": "mm"}},
    )
    err = fails(capsys, ["shear", str(cfg), "--out", str(tmp_path / "o")])
    assert "profile.csv" in err


def test_joint_outside_the_box(tmp_path, capsys):
    cfg = write(tmp_path, joint={**BASE["joint"], "level": "25 mm"})  # the box is 20 mm high
    err = fails(capsys, ["shear", str(cfg), "--out", str(tmp_path / "o")])
    assert "outside the specimen" in err


def test_bad_normal_stress_list(tmp_path, capsys):
    cfg = write(tmp_path)
    err = fails(
        capsys, ["shear", str(cfg), "--out", str(tmp_path / "o"), "--normal-stress", "1,0MPa"]
    )
    assert "--normal-stress" in err


class Killed(BaseException):
    """Stands for SIGKILL: nothing after it runs, not even the except clauses of the run."""


@pytest.mark.parametrize("box", boxes())
def test_resume_after_a_kill_gives_the_uninterrupted_history(box, tmp_path, monkeypatch, capsys):
    sections = {
        "specimen": {**BASE["specimen"], **BOXES[box]},
        "shearing": {**BASE["shearing"], "displacement": "0.3 mm", "checkpoint_seconds": 0.5},
    }
    cfg = ShearConfig.model_validate({**copy.deepcopy(BASE), **sections})
    straight = run_shear(cfg, tmp_path / "straight", progress=False)

    rows = {"n": 0}
    real_row = shear_mod.ShearLoop.row

    def dying_row(self):
        rows["n"] += 1
        if rows["n"] > 0.6 * straight["steps"] / cfg.shearing.sample_every:
            raise Killed
        return real_row(self)

    monkeypatch.setattr(shear_mod.ShearLoop, "row", dying_row)
    killed = tmp_path / "killed"
    with pytest.raises(Killed):
        run_shear(cfg, killed, progress=False)
    monkeypatch.setattr(shear_mod.ShearLoop, "row", real_row)
    assert (killed / "checkpoint" / "state.previous.json").exists()  # two checkpoints kept
    # Copies: one with a flipped byte in its newest world, one with both states deleted.
    damaged, stateless = tmp_path / "damaged", tmp_path / "stateless"
    shutil.copytree(killed, damaged)
    shutil.copytree(killed, stateless)
    newest = json.loads((damaged / "checkpoint" / "state.json").read_text())
    world = damaged / "checkpoint" / newest["world_file"]
    data = bytearray(world.read_bytes())
    data[len(data) // 2] ^= 0x01
    world.write_bytes(bytes(data))
    for name in ("state.json", "state.previous.json"):
        (stateless / "checkpoint" / name).unlink()
    err = fails(capsys, ["resume", str(stateless)])
    assert "state.json is missing" in err and "consolidated" not in err, err
    # config.toml edited after the start (1 -> 2 MPa): refused, naming the field, nothing touched.
    toml = killed / "config.toml"
    started = toml.read_text()
    toml.write_text(started.replace("stress = 1000000.0", "stress = 2000000.0", 1))
    err = fails(capsys, ["resume", str(killed)])
    assert "normal.stress: 1000000.0 -> 2000000.0" in err, err
    assert "resumed_utc" not in json.loads((killed / "provenance.json").read_text())
    toml.write_text(started)
    # The CLI path: `jointlab resume DIR`.
    with pytest.raises(SystemExit) as e:
        main(["resume", str(killed), "--quiet"])
    assert e.value.code == 0
    assert "report:" in capsys.readouterr().out
    prov = json.loads((killed / "provenance.json").read_text())
    assert prov["resumed_utc"] >= prov["created_utc"]
    a = pd.read_csv(tmp_path / "straight" / "history.csv")
    b = pd.read_csv(killed / "history.csv")
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    # The damaged copy: refused by its checksum, resumed from the previous checkpoint, the same.
    with pytest.warns(UserWarning, match="is damaged.*resuming from the previous checkpoint"):
        resume_shear(damaged, progress=False)
    assert (damaged / "history.csv").read_bytes() == (killed / "history.csv").read_bytes()
    # Once finished there is nothing left to resume: one line, exit 2.
    err = fails(capsys, ["resume", str(killed)])
    assert "finished run" in err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert "no config.toml" in fails(capsys, ["resume", str(empty)])
    assert (tmp_path / "straight" / "history.csv").read_bytes() == (
        killed / "history.csv"
    ).read_bytes()


def test_the_demo_config_is_packaged_and_valid():
    from jointlab.commands.shear import DEMO_CONFIG
    from jointlab.config import load_config

    cfg = load_config(DEMO_CONFIG, ShearConfig)
    # The soft gypsum joint study: JRC 16.8, JCS 4.42 MPa, phi_b 37.5 deg, CNL at 1 MPa.
    assert cfg.joint.profile.kind == "jrc" and cfg.joint.profile.jrc == 16.8
    assert cfg.theory.jcs == 4.42e6 and cfg.normal.stress == 1e6 and cfg.normal.k_cns is None
    assert cfg.inertial_number() < 1e-3
    profile = cfg.joint.profile.build(cfg.specimen.width)
    assert profile.length == pytest.approx(cfg.specimen.width, rel=0.01)
