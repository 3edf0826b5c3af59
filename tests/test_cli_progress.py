"""A run whose output goes to a file, not a terminal: a plain line per set-up stage and progress
lines without the redrawn bar (no carriage returns, no terminal codes), results on stdout."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import tomli_w

import jointlab

# A UCS specimen of ~120 discs, stopped at 0.4% strain: the whole command takes seconds.
TINY_UCS = {
    "threads": 1,
    "specimen": {
        "width": "8 mm",
        "height": "16 mm",
        "r_min": "0.4 mm",
        "r_max": "0.66 mm",
        "porosity": 0.165,
        "porosity_tolerance": 0.02,
        "isotropic_stress": "0.1 MPa",
        "seed": 1,
    },
    "material": {"emod": "1 GPa", "pb_emod": "1 GPa", "pb_ten": "4 MPa", "pb_coh": "4 MPa"},
    "loading": {"strain_rate": "1 /s", "sample_every": 100},
    "stop": {"max_strain": 0.004},
}


def test_redirected_output_gets_plain_stage_and_progress_lines(tmp_path):
    config = tmp_path / "ucs.toml"
    config.write_text(tomli_w.dumps(TINY_UCS))
    # The package this test imported (the source tree, or an installed copy), for the child too.
    env = dict(os.environ, PYTHONPATH=str(Path(jointlab.__file__).resolve().parents[1]))
    env.pop("FORCE_COLOR", None)
    with open(tmp_path / "err.log", "w") as err, open(tmp_path / "out.log", "w") as out:
        proc = subprocess.run(
            [
                sys.executable,
                "-m",
                "jointlab.cli",
                "ucs",
                str(config),
                "--out",
                str(tmp_path / "r"),
            ],
            stdout=out,
            stderr=err,
            env=env,
            timeout=300,
        )
    log = (tmp_path / "err.log").read_text()
    assert proc.returncode == 0, log
    assert "\r" not in log and "\x1b" not in log, repr(log)
    lines = log.splitlines()
    # A line per genesis stage: each stage name once in a row (a run of seconds repeats none).
    stages = [
        ln.removeprefix("specimen genesis: ").split(",")[0] for ln in lines if "genesis" in ln
    ]
    assert stages[0] == "placed" and stages[-1] == "bonded", lines
    assert all(a != b for a, b in zip(stages, stages[1:], strict=False)), stages
    # The progress line: at the first sample and at the end (well within a minute of it),
    # with the percentage in place of the bar.
    progress = [ln for ln in lines if ln.startswith("UCS axial strain")]
    assert len(progress) == 2, lines
    assert progress[0].startswith("UCS axial strain 1% ") or progress[0].startswith(
        "UCS axial strain 0% "
    ), progress
    assert " stress " in progress[1] and "peak" in progress[1] and progress[1].endswith("elapsed")
    assert "#" not in log and "[" not in "".join(progress)
    assert all(ln.startswith(("specimen genesis: ", "UCS axial strain")) for ln in lines), lines
    stdout = (tmp_path / "out.log").read_text()
    assert stdout.startswith("ucs_pa: ") and "report: " in stdout
