"""``jointlab profile ...`` and ``jointlab barton``: output, files, and exit 2 on bad input."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from jointlab.profiles import read_profile

PYTHON_DIR = Path(__file__).resolve().parents[1] / "python"


def test_generate_phv_and_estimate_json(tmp_path, cli):
    path = tmp_path / "p.csv"
    code, out, _ = cli(
        [
            "profile",
            "generate",
            "--jrc",
            "16.8",
            "--length",
            "100mm",
            "--seed",
            "1",
            "--out",
            str(path),
        ]
    )
    assert code == 0 and "401 points" in out
    assert len(read_profile(path)) == 401
    code, out, _ = cli(["profile", "estimate", str(path), "--json"])
    assert code == 0
    d = json.loads(out)  # one JSON object and nothing else on stdout
    for key in (
        "z2",
        "jrc_tse_cruden",
        "jrc_yu_vayssade",
        "jrc_phv",
        "rms_m",
        "max_angle_deg",
        "sampling_interval_m",
        "points",
        "length_m",
    ):
        assert key in d
    assert d["points"] == 401 and d["length_m"] == pytest.approx(0.1)
    assert set(d["jrc_yu_vayssade"]) == {"0.25mm", "0.5mm", "1.0mm"}
    # One seed's PHV estimate scatters by about 0.5 JRC (see the generator tests); 2 is 4 sigma.
    assert abs(d["jrc_phv"] - 16.8) < 2.0


def test_same_seed_same_file(tmp_path, cli):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    for p in (a, b):
        cli(["profile", "generate", "--jrc", "10", "--seed", "4", "--out", str(p)])
    assert a.read_text() == b.read_text()


def test_generate_sawtooth_dxf_and_estimate(tmp_path, cli):
    path = tmp_path / "s.dxf"
    code, _, _ = cli(
        [
            "profile",
            "generate",
            "--sawtooth",
            "20deg",
            "--base",
            "10mm",
            "--out",
            str(path),
            "--unit",
            "mm",
        ]
    )
    assert code == 0
    code, out, _ = cli(["profile", "estimate", str(path), "--json"])
    d = json.loads(out)
    assert d["z2"] == pytest.approx(math.tan(math.radians(20.0)), rel=1e-12)
    assert d["max_angle_deg"] == pytest.approx(20.0, abs=1e-9)
    assert d["length_m"] == pytest.approx(0.1)


def test_generate_irregular_and_sinusoid(tmp_path, cli):
    p = tmp_path / "i.csv"
    code, _, _ = cli(
        [
            "profile",
            "generate",
            "--angles",
            "10,20,30",
            "--base",
            "10mm",
            "--length",
            "60mm",
            "--out",
            str(p),
        ]
    )
    assert code == 0
    angles = read_profile(p).segment_angles_deg
    assert angles[:6] == pytest.approx([10, -10, 20, -20, 30, -30], abs=1e-9)
    q = tmp_path / "s.csv"
    code, _, _ = cli(
        ["profile", "generate", "--sine-amplitude", "1mm", "--wavelength", "20mm", "--out", str(q)]
    )
    assert code == 0 and read_profile(q).y.max() == pytest.approx(1e-3, rel=1e-3)


def test_estimate_table(tmp_path, cli):
    path = tmp_path / "p.csv"
    cli(["profile", "generate", "--jrc", "10", "--seed", "2", "--out", str(path)])
    code, out, _ = cli(["profile", "estimate", str(path)])
    assert code == 0 and "JRC Tse & Cruden" in out and "Z2" in out


def test_plot_writes_a_png(tmp_path, cli):
    path = tmp_path / "p.csv"
    cli(["profile", "generate", "--jrc", "10", "--seed", "2", "--out", str(path)])
    png = tmp_path / "p.png"
    code, _, _ = cli(["profile", "plot", str(path), "--out", str(png)])
    assert code == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_barton_table_and_json(cli):
    args = [
        "barton",
        "--jrc",
        "16.8",
        "--jcs",
        "4.42MPa",
        "--phi-b",
        "37.5",
        "--normal-stress",
        "0.4,1,2MPa",
    ]
    code, out, _ = cli(args)
    assert code == 0
    # The soft gypsum joint study gives 0.572, 1.124, 1.884 MPa.
    for tau in ("0.5719", "1.1241", "1.8838"):
        assert tau in out
    code, out, _ = cli([*args, "--json"])
    rows = json.loads(out)
    assert [r["normal_stress_pa"] for r in rows] == [4e5, 1e6, 2e6]
    # Same 0.5 % as the criterion test: the paper's values are rounded to 3 decimals.
    for r, tau in zip(rows, (0.572e6, 1.124e6, 1.884e6), strict=True):
        assert r["peak_shear_stress_pa"] == pytest.approx(tau, rel=5e-3)


def _bad_csv(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("x,y\n0,0\n1,1\n1,2\n")
    return p


def _bad_dxf(tmp_path):
    p = tmp_path / "bad.dxf"
    p.write_text("not a dxf\n")
    return p


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (lambda t: ["profile", "estimate", str(_bad_csv(t))], "bad.csv line 4"),
        (lambda t: ["profile", "estimate", str(_bad_dxf(t))], "bad.dxf"),
        (lambda t: ["profile", "estimate", str(t / "missing.csv")], "does not exist"),
        (lambda t: ["profile", "plot", str(_bad_csv(t)), "--out", str(t / "x.png")], "line 4"),
        (
            lambda t: [
                "profile",
                "generate",
                "--jrc",
                "10",
                "--sawtooth",
                "20",
                "--out",
                str(t / "p.csv"),
            ],
            "exactly one",
        ),
        (lambda t: ["profile", "generate", "--out", str(t / "p.csv")], "exactly one"),
        (
            lambda t: [
                "profile",
                "generate",
                "--jrc",
                "10",
                "--length",
                "100 furlongs",
                "--out",
                str(t / "p.csv"),
            ],
            "furlongs",
        ),
        (lambda t: ["profile", "generate", "--jrc", "30", "--out", str(t / "p.csv")], "jrc"),
        (
            lambda t: [
                "profile",
                "generate",
                "--sawtooth",
                "20",
                "--length",
                "105mm",
                "--out",
                str(t / "p.csv"),
            ],
            "whole number",
        ),
        (
            lambda t: [
                "barton",
                "--jrc",
                "16.8",
                "--jcs",
                "4.42MPa",
                "--phi-b",
                "37.5",
                "--normal-stress",
                "-1MPa",
            ],
            "normal_stress",
        ),
        (
            lambda t: [
                "barton",
                "--jrc",
                "16.8",
                "--jcs",
                "4.42XPa",
                "--phi-b",
                "37.5",
                "--normal-stress",
                "1MPa",
            ],
            "XPa",
        ),
        (
            lambda t: ["barton", "--jrc", "16.8", "--jcs", "4.42MPa", "--normal-stress", "1MPa"],
            "exactly one",
        ),
        (
            lambda t: [
                "barton",
                "--jrc",
                "abc",
                "--jcs",
                "4.42MPa",
                "--phi-b",
                "30",
                "--normal-stress",
                "1MPa",
            ],
            "abc",
        ),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, argv, fragment, cli):
    code, out, err = cli(argv(tmp_path))
    assert code == 2
    assert "Traceback" not in err + out
    assert err.startswith("error:") and fragment in err
    assert len(err.strip().splitlines()) <= 2


def test_subprocess_exit_code_and_no_traceback(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(PYTHON_DIR))
    proc = subprocess.run(
        [sys.executable, "-m", "jointlab.cli", "profile", "estimate", str(_bad_csv(tmp_path))],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "bad.csv line 4" in proc.stderr


def test_missing_option_exits_2_without_traceback(cli):
    code, out, err = cli(["barton", "--jrc", "16.8"])
    assert code == 2 and "Traceback" not in err + out
