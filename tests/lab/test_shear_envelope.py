"""Several normal stresses through Dask (`jointlab shear --normal-stress`): one run folder each,
an envelope folder whose Mohr-Coulomb fit and Barton curve are the theory module's, more
broken bonds at higher normal stress on a rough joint, and a failed run that loses nothing."""

import json

import numpy as np
import pandas as pd
import pytest
from shear_configs import SMALL, config

from jointlab.lab.shear.envelope import run_envelope, variants, write_envelope
from jointlab.theory.barton import barton_peak_shear_strength
from jointlab.theory.mohr_coulomb import fit_mohr_coulomb

STRESSES = [0.5e6, 1e6, 2e6]
ROUGH = dict(
    joint={"profile": {"kind": "jrc", "jrc": 16.0, "seed": 2}},
    # Weak bonds (2 MPa) so the asperities shear off within 0.6 mm at these stresses.
    material={"pb_ten": "2 MPa", "pb_coh": "2 MPa"},
    theory={"jrc": 16.0, "jcs": "8 MPa"},
)


@pytest.fixture(scope="module")
def rough(tmp_path_factory):
    out = tmp_path_factory.mktemp("envelope")
    cfg = config(**ROUGH)
    summary = run_envelope(cfg, out, stresses=STRESSES, workers=2)
    return out, cfg, summary


@pytest.mark.validation
def test_one_folder_per_normal_stress_and_an_envelope(rough):
    out, _, summary = rough
    assert summary["succeeded"] == 3 and summary["failed"] == {}
    for name in ["sn_0.5MPa", "sn_1MPa", "sn_2MPa"]:
        assert (out / name / "summary.json").exists()
    for name in ["envelope.csv", "envelope.png", "summary.json", "report.html"]:
        assert (out / "envelope" / name).exists()


@pytest.mark.validation
def test_fit_and_barton_are_the_theory_modules(rough):
    out, _, summary = rough
    env = pd.read_csv(out / "envelope" / "envelope.csv")
    np.testing.assert_allclose(env.normal_stress_set_pa, STRESSES)
    # The points sit at the normal stress of each peak: CNL, so within the servo's 2% or so.
    np.testing.assert_allclose(env.normal_stress_at_peak_pa, STRESSES, rtol=0.05)
    fit = fit_mohr_coulomb(env.normal_stress_at_peak_pa, env.peak_shear_stress_pa)
    assert summary["mohr_coulomb_cohesion_pa"] == pytest.approx(fit.cohesion, rel=1e-12)
    assert summary["mohr_coulomb_friction_angle_deg"] == pytest.approx(
        fit.friction_angle_deg, rel=1e-12
    )
    phi_b = np.degrees(np.arctan(0.5))  # the default basic friction: atan(sj_fric)
    barton = barton_peak_shear_strength(
        env.normal_stress_at_peak_pa, jrc=16.0, jcs=8e6, phi_b_deg=phi_b
    )
    np.testing.assert_allclose(summary["barton_peak_shear_stress_pa"], barton, rtol=1e-12)
    # Each run's peak is the envelope's.
    for _, row in env.iterrows():
        s = json.loads((out / row["run"] / "summary.json").read_text())
        assert s["peak_shear_stress_pa"] == pytest.approx(row["peak_shear_stress_pa"], rel=1e-12)
        assert s["normal_stress_at_peak_pa"] == row["normal_stress_at_peak_pa"]


@pytest.mark.validation
def test_higher_normal_stress_breaks_more_bonds(rough):
    out, _, _ = rough
    broken = [
        json.loads((out / n / "summary.json").read_text())["broken_bond_fraction"]
        for n in ["sn_0.5MPa", "sn_1MPa", "sn_2MPa"]
    ]
    assert broken[0] < broken[1] < broken[2], broken
    assert broken[0] >= 0


def test_a_failed_run_is_recorded_and_the_others_kept(tmp_path):
    cfg = config(**ROUGH)
    runs = variants(cfg, [1e6, 2e6], None)
    ok = {
        "peak_shear_stress_pa": 6e5,
        "normal_stress_at_peak_pa": 1.01e6,
        "residual_shear_stress_pa": 5e5,
        "residual_normal_stress_pa": 0.99e6,
        "jrc": None,
    }
    results = {
        "sn_1MPa": {"ok": True, "summary": ok},
        "sn_2MPa": {"ok": False, "error": "UnstableError: blew up"},
    }
    summary = write_envelope(tmp_path / "env", cfg, runs, results)
    assert summary["succeeded"] == 1
    assert summary["failed"] == {"sn_2MPa": "UnstableError: blew up"}
    assert summary["envelope_runs"] == ["sn_1MPa"]
    assert summary["envelope_normal_stresses_pa"] == [1e6]
    env = pd.read_csv(tmp_path / "env" / "envelope.csv")
    assert list(env.run) == ["sn_1MPa"]
    assert (env.normal_stress_set_pa[0], env.normal_stress_at_peak_pa[0]) == (1e6, 1.01e6)
    assert "mohr_coulomb_cohesion_pa" not in summary  # one stress: nothing to fit


def test_one_stress_envelope(tmp_path):
    # The small box's planar joint at one stress, through the local cluster: one run folder,
    # an envelope of one row that is that run's peak, and no Mohr-Coulomb fit (it needs two).
    cfg = config(specimen=SMALL, shearing={"circles": 0})
    summary = run_envelope(cfg, tmp_path, stresses=[1e6], workers=1)
    assert summary["succeeded"] == 1 and summary["failed"] == {}
    assert "mohr_coulomb_cohesion_pa" not in summary
    env = pd.read_csv(tmp_path / "envelope" / "envelope.csv")
    run = json.loads((tmp_path / env.run.iloc[0] / "summary.json").read_text())
    assert env.peak_shear_stress_pa.iloc[0] == pytest.approx(run["peak_shear_stress_pa"], rel=1e-12)
    # The joint slides at mu sigma_n: within 5%, as test_shear.py's small box (same specimen).
    assert run["peak_shear_stress_pa"] == pytest.approx(0.5 * 1e6, rel=0.05)


def test_an_existing_scheduler_runs_the_variants(tmp_path):
    from dask.distributed import LocalCluster

    cfg = config(specimen=SMALL, shearing={"displacement": "0.1 mm", "circles": 0})
    with LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        summary = run_envelope(
            cfg, tmp_path, stresses=[0.5e6, 1e6], scheduler=cluster.scheduler_address
        )
    assert summary["succeeded"] == 2
    env = pd.read_csv(tmp_path / "envelope" / "envelope.csv")
    # Planar joint, mu = 0.5: the peaks rise with the normal stress.
    assert env.peak_shear_stress_pa.iloc[1] > env.peak_shear_stress_pa.iloc[0]


def test_variants_change_the_stress_and_nothing_else():
    # Every field but the normal condition is the base config's, bit for bit: angles included
    # (a plain dump gives bare radians, which would validate again as degrees).
    cfg = config(theory={"phi_b": 37.5, "jrc": 16.0, "jcs": "8 MPa"})
    for name, v in variants(cfg, [2e6, 3e6], [None, 1e9]).items():
        assert v.model_dump(exclude={"normal"}) == cfg.model_dump(exclude={"normal"}), name
        assert v.material.pb_fa == cfg.material.pb_fa  # 30 deg, in radians
        assert v.normal.stress in (2e6, 3e6)
