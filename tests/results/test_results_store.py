"""RunFolder: creation rules, config, provenance, histories (CSV + Parquet), tables, summary."""

import json
import math
import os
import stat
import tomllib

import numpy as np
import pandas as pd
import pytest
from pydantic import BaseModel

from jointlab.errors import JointlabError
from jointlab.results import ResultsError, RunFolder
from jointlab.results.display import summary_unit
from jointlab.results.files import atomic_write, display_factor


def test_new_folder_and_non_empty_refused(tmp_path):
    run = RunFolder(tmp_path / "a" / "run")
    assert run.root.is_dir() and run.path("x.csv") == run.root / "x.csv"
    other = tmp_path / "notes"
    other.mkdir()
    (other / "thesis.tex").write_text("precious")
    with pytest.raises(JointlabError, match="not empty"):
        RunFolder(other)
    # overwrite only deletes what looks like a run folder
    with pytest.raises(ResultsError, match="does not look like a jointlab run folder"):
        RunFolder(other, overwrite=True)
    assert (other / "thesis.tex").exists()
    with pytest.raises(ResultsError, match="nothing to resume"):
        RunFolder(other, resume=True)
    with pytest.raises(ResultsError, match="exclude"):
        RunFolder(other, overwrite=True, resume=True)
    (tmp_path / "file").write_text("x")
    with pytest.raises(ResultsError, match="is a file"):
        RunFolder(tmp_path / "file")


def test_overwrite_a_run_folder(tmp_path):
    run = RunFolder(tmp_path / "r")
    run.write_config({"a": 1})
    (run.root / "snapshots").mkdir()
    (run.root / "snapshots" / "p.vtp").write_text("x")
    RunFolder(tmp_path / "r", overwrite=True)
    assert list((tmp_path / "r").iterdir()) == []


class Box(BaseModel):
    width_m: float = 0.1
    note: str | None = None
    stresses_pa: list[float] = [1e6, 2e6]


class ShearTest(BaseModel):
    name: str = "shear"
    box: Box = Box()
    seed: int = 7


def test_config_from_pydantic_and_dict(tmp_path):
    run = RunFolder(tmp_path / "r")
    run.write_config(ShearTest())
    data = tomllib.loads(run.path("config.toml").read_text())
    assert data == {"name": "shear", "seed": 7, "box": {"width_m": 0.1, "stresses_pa": [1e6, 2e6]}}
    assert run.read_config() == data
    run.write_config({"k": np.float64(2.5), "n": np.int64(3), "skip": None, "t": (1, 2)})
    assert run.read_config() == {"k": 2.5, "n": 3, "t": [1, 2]}
    with pytest.raises(ResultsError, match="pydantic model or a dict"):
        run.write_config([1, 2])


def test_provenance(tmp_path):
    run = RunFolder(tmp_path / "r")
    run.write_provenance(seed=42, threads=2, stage="test", value=np.float32(1.5))
    p = json.loads(run.path("provenance.json").read_text())
    for key in (
        "jointlab_version",
        "git_revision",
        "python_version",
        "numpy_version",
        "platform",
        "created_utc",
        "command_line",
    ):
        assert key in p
    assert p["seed"] == 42 and p["threads"] == 2 and p["stage"] == "test" and p["value"] == 1.5
    # This test runs from the source checkout, so the revision is a commit hash.
    assert p["git_revision"] is None or len(p["git_revision"]) == 40


def test_history_csv_then_parquet(tmp_path):
    run = RunFolder(tmp_path / "r")
    with run.history(flush_seconds=0.0) as h:
        for i in range(5):
            h.append(
                {
                    "step": i * 100,
                    "shear_displacement_m": np.float64(i * 1e-4),
                    "shear_stress_pa": 1e6 / 3 * i if i != 2 else math.nan,
                    "servo_ok": i % 2 == 0,
                }
            )
        # rows are on disk before close: a killed run keeps them
        lines = run.path("history.csv").read_text().splitlines()
        assert lines[0] == "step,shear_displacement_m,shear_stress_pa,servo_ok"
        assert len(lines) == 6 and lines[3].split(",")[2] == ""
        assert not run.path("history.parquet").exists()
    csv = pd.read_csv(run.path("history.csv"))
    pq = pd.read_parquet(run.path("history.parquet"))
    pd.testing.assert_frame_equal(csv, pq)
    assert pq["shear_stress_pa"].iloc[1] == 1e6 / 3  # exact round trip
    assert math.isnan(pq["shear_stress_pa"].iloc[2])
    assert pq["step"].dtype == np.int64 and pq["servo_ok"].dtype == bool


def test_history_rejects_changed_columns(tmp_path):
    h = RunFolder(tmp_path / "r").history("h")
    h.append({"a": 1, "b": 2.0})
    with pytest.raises(ResultsError, match=r"row 2 .*missing \['b'\], unexpected \['c'\]"):
        h.append({"a": 1, "c": 2.0})
    with pytest.raises(ResultsError, match="numbers or strings"):
        h.append({"a": [1], "b": 2.0})
    h.close()
    with pytest.raises(ResultsError, match="closed"):
        h.append({"a": 1, "b": 2.0})


def test_tables_and_cracks(tmp_path):
    run = RunFolder(tmp_path / "r")
    run.write_table("contacts", {"a": [0, 1], "force": np.array([[1.0, 2.0], [3.0, 4.0]])})
    t = pd.read_csv(run.path("contacts.csv"))
    assert list(t.columns) == ["a", "force_x", "force_y"] and t["force_y"].tolist() == [2, 4]
    with pytest.raises(ResultsError, match="same length .*a has 2, b has 3"):
        run.write_table("bad", {"a": [0, 1], "b": [1, 2, 3]})
    cracks = {
        "time": np.array([1e-3, 2e-3]),
        "step": np.array([10, 20], dtype=np.uint64),
        "x": np.array([0.01, 0.02]),
        "y": np.array([0.0, 0.005]),
        "mode": np.array([0, 1], dtype=np.uint8),
        "a": np.array([0, 2]),
        "b": np.array([1, 3]),
        "width": np.array([1e-3, 2e-3]),
        "normal_stress": np.array([-1e6, 2e6]),
        "shear_stress": np.array([1e5, 3e6]),
    }
    run.write_cracks(cracks)
    c = pd.read_csv(run.path("cracks.csv"))
    assert list(c.columns) == [
        "time_s",
        "step",
        "x_m",
        "y_m",
        "mode",
        "mode_name",
        "a",
        "b",
        "width_m",
        "normal_stress_pa",
        "shear_stress_pa",
    ]
    assert c["mode_name"].tolist() == ["tension", "shear"]
    assert c["normal_stress_pa"].tolist() == [-1e6, 2e6]
    run.write_cracks({k: v[:0] for k, v in cracks.items()})
    assert len(pd.read_csv(run.path("cracks.csv"))) == 0


def test_summary_json(tmp_path):
    run = RunFolder(tmp_path / "r")
    run.write_summary(
        {
            "zeta": 1,
            "peak_shear_stress_pa": np.float64(1.25e6),
            "residual_shear_stress_pa": float("nan"),
            "particles": np.int64(1200),
            "curve": np.array([1.0, np.inf]),
        }
    )
    text = run.path("summary.json").read_text()
    s = json.loads(text)
    assert list(s) == sorted(s)
    assert s["residual_shear_stress_pa"] is None and s["curve"] == [1.0, None]
    assert s["particles"] == 1200 and s["peak_shear_stress_pa"] == 1.25e6


def test_helpers(tmp_path):
    p = atomic_write(tmp_path / "f.txt", "hello")
    assert p.read_text() == "hello" and [x.name for x in tmp_path.iterdir()] == ["f.txt"]
    assert display_factor("MPa") == 1e6 and display_factor("mm") == 1e-3
    assert display_factor("") == 1 and display_factor("%") == 0.01
    with pytest.raises(ResultsError, match="unknown display unit"):
        display_factor("furlong")
    assert summary_unit("peak_shear_stress_pa") == ("MPa", 1e6)
    assert summary_unit("k_cns_pa_per_m") == ("GPa/m", 1e9)
    assert summary_unit("particles") == ("", 1.0)
    assert summary_unit("shear_velocity_m_per_s") == ("mm/s", 1e-3)
    assert summary_unit("broken_bond_fraction") == ("%", 0.01)
    assert summary_unit("porosity") == ("%", 0.01)
    assert summary_unit("tilt_rad")[0] == "deg"


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_atomic_writes_keep_the_umask(tmp_path, umask):
    # A temp file from tempfile.mkstemp is 0600 whatever the umask; renamed, it hid summary.json
    # and every .vtp from colleagues while the PNGs beside them were readable.
    old = os.umask(umask)
    try:
        p = atomic_write(tmp_path / "summary.json", "{}")
        plain = tmp_path / "plain.txt"
        plain.write_text("x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(p.stat().st_mode) == stat.S_IMODE(plain.stat().st_mode) == 0o666 & ~umask
