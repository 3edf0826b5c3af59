"""Direct shear on a small planar joint: the smooth joint's friction, the CNL servo, the
measurements and the run folder; on the fast tier's 20 x 12 mm box and, in the validation tier,
on the 30 x 20 mm one."""

import json
import math

import numpy as np
import pandas as pd
import pytest
from shear_configs import BOXES, boxes, config

from jointlab.lab.shear.run import run_shear
from jointlab.results.vtk import read_pvd, read_vtp

MU, SIGMA = 0.5, 1e6
# Overlapping circles of 2.5 mm (the radius 3 circles get in the 30 mm box) spaced 1.25 mm
# tile the joint from one radius past either end: see
# test_measurement_circles_see_the_joint_stress.
CIRCLES = {"small": 13, "base": 21}
# The CNL servo's worst error while shearing: measured 1.5% in the 30 x 20 mm box; 2.5-3.1% in
# the 20 x 12 mm one (seeds 3-5), whose ~15 contacts across change the joint's stiffness in
# larger steps as they form and part. The small box's bound is 5%; the 2% the shear test
# promises is checked on the larger box.
SERVO = {"small": 0.05, "base": 0.02}


@pytest.fixture(scope="module", params=boxes())
def planar(request, tmp_path_factory):
    box = request.param
    out = tmp_path_factory.mktemp(f"planar_{box}")
    shearing = {"snapshots_at": ["0.3 mm"], "circles": CIRCLES[box], "circle_radius": "2.5 mm"}
    summary = run_shear(config(specimen=BOXES[box], shearing=shearing), out, progress=False)
    return out, summary, pd.read_csv(out / "history.csv"), box


def sliding(h: pd.DataFrame) -> pd.DataFrame:
    # Past the elastic rise (~0.1 mm at ks = 8 GPa/m: mu sigma / ks = 0.06 mm) the joint slides.
    return h[h.shear_displacement_m > 0.2e-3]


def test_planar_joint_peak_and_residual_are_mu_sigma(planar):
    _, s, _, _ = planar
    # Within 5% of mu_j sigma_n. Measured at I = 5e-5: peak +3.1%, residual +0.3% (30 x 20 mm);
    # peak +2.0 to +4.4%, residual -0.7 to +1.6% (20 x 12 mm, seeds 3-5); what is left is the
    # block's inertia (the reaction swings by ~1.5% as contacts slip).
    assert s["peak_shear_stress_pa"] == pytest.approx(MU * SIGMA, rel=0.05)
    assert s["residual_shear_stress_pa"] == pytest.approx(MU * SIGMA, rel=0.05)
    # Patton (mu sigma_n on a level planar joint) at the normal stress of the peak, and at
    # sigma_n0 beside it.
    sn_peak = s["normal_stress_at_peak_pa"]
    assert s["patton_peak_shear_stress_pa"] == pytest.approx(MU * sn_peak, rel=1e-12)
    assert s["patton_peak_shear_stress_at_sigma_n0_pa"] == pytest.approx(MU * SIGMA, rel=1e-12)


def test_cnl_servo_holds_the_normal_stress(planar):
    _, s, h, box = planar
    # Within SERVO[box] of the target throughout the shearing.
    err = np.abs(h.normal_stress_pa - SIGMA) / SIGMA
    assert err.max() <= SERVO[box]
    assert s["normal_stress_max_error_fraction"] == pytest.approx(err.max(), rel=1e-9)
    assert s["boundary_condition"] == "CNL"


def test_box_reaction_and_joint_contacts_agree(planar):
    _, _, h, _ = planar
    h = sliding(h)
    # Two measures of one force: the wall reaction also carries the block's inertia (zero on
    # average), so their means agree closely (measured 0.6% apart; 0.3-0.4% in the small box);
    # 2% leaves room for noise.
    assert h.shear_stress_pa.mean() == pytest.approx(h.shear_stress_contacts_pa.mean(), rel=0.02)
    # The contacts across carry the normal stress too (same length, compression positive).
    assert h.normal_stress_contacts_pa.mean() == pytest.approx(SIGMA, rel=0.02)


def test_only_smooth_joints_cross_the_joint(planar):
    _, _, h, _ = planar
    assert (h.joint_contacts > 10).all()
    assert (h.joint_contacts_other == 0).all()


# Only on the 30 x 20 mm box: in the 20 x 12 mm one the 13 circles read 1.018 and 1.091 sigma_n
# on average for seeds 3 and 4, a draw over too few discs for the 5% asked here.
@pytest.mark.parametrize(
    "planar", [pytest.param("base", marks=pytest.mark.validation)], indirect=True
)
def test_measurement_circles_see_the_joint_stress(planar):
    _, _, h, box = planar
    h = sliding(h)
    cols = [c for c in h.columns if c.startswith("circle") and c.endswith("_shear_stress_pa")]
    assert len(cols) == CIRCLES[box]
    tau = float(np.mean([h[c].mean() for c in cols]))
    sig = float(np.mean([h[c.replace("shear", "normal")].mean() for c in cols]))
    # Frictionless lateral walls: every horizontal plane carries the whole normal load, so the
    # circles, on average along the joint, read sigma_n. One circle holds ~30 discs and reads
    # sigma_n within 19-26% (std over the joint, measured for seeds 3-6), so the mean of 3 is
    # a draw (0.78-1.09 sigma_n over those seeds and two genesis versions); the 21 circles
    # spaced 1.25 mm cover the joint from one radius past either end and read 0.970-1.040
    # sigma_n on the same specimens (the x weighting at the ends is what is left): 5%.
    assert sig == pytest.approx(SIGMA, rel=0.05)
    # The shear force enters each block through its lateral wall, so on horizontal planes it
    # grows from 0 at the far platen to tau at the joint. Taken as linear over the half-height
    # h, the circle average (mean |z| over a disc is 4R / (3 pi)) is tau (1 - 4R / (3 pi h)).
    # The wall load is not exactly uniform: 15%.
    r, h_half = 2.5e-3, 10e-3  # the circle radius; the half-height of the box
    assert tau == pytest.approx(MU * SIGMA * (1 - 4 * r / (3 * math.pi * h_half)), rel=0.15)


def test_run_folder_files(planar):
    out, s, h, _ = planar
    for name in [
        "config.toml",
        "provenance.json",
        "history.csv",
        "history.parquet",
        "cracks.csv",
        "summary.json",
        "report.html",
        "shear_stress.png",
        "normal_stress.png",
        "cracks.png",
        "force_chains_peak.png",
        "crack_map.png",
        "profile.png",
        "particles.pvd",
    ]:
        assert (out / name).exists(), name
    assert json.loads((out / "summary.json").read_text())["steps"] == s["steps"]
    for col in [
        "shear_displacement_m",
        "shear_stress_pa",
        "normal_stress_pa",
        "normal_displacement_m",
        "cracks_tension",
        "cracks_shear",
        "broken_bond_fraction",
        "joint_contacts",
        "kinetic_energy_j_per_m",
    ]:
        assert col in h.columns, col
    assert h.shear_displacement_m.iloc[-1] >= 0.6e-3
    assert not (out / "checkpoint").exists()  # cleared once the run finished
    report = (out / "report.html").read_text()
    assert "shear_stress.png" in report and "force_chains_peak.png" in report
    assert report.count('<img src="data:image/png;base64,') == 8


def test_vtp_snapshots_hold_the_specimen(planar):
    out, s, _, _ = planar
    series = read_pvd(out / "particles.pvd")
    names = [f for _, f in series]
    # The requested snapshot at 0.3 mm, the peak and the end.
    assert any("u0.3mm" in f for f in names)
    assert any("peak" in f for f in names)
    assert any("end" in f for f in names)
    end = read_vtp(out / [f for f in names if "end" in f][0])
    assert end["points"].shape == (s["particles"], 3)
    r = end["point_data"]["radius"]
    # Radii do not change while shearing: the peak snapshot holds the same ones; their mean
    # lies inside the configured range (genesis grows a few floaters past r_max).
    peak = read_vtp(out / [f for f in names if "peak" in f][0])
    np.testing.assert_array_equal(peak["point_data"]["radius"], r)
    assert 0.4e-3 < r.mean() < 0.66e-3
    contacts = read_pvd(out / "contacts.pvd")
    c = read_vtp(out / [f for _, f in contacts if "end" in f][0])
    fn = c["cell_data"]["normal_force"]
    assert fn.size > s["particles"]  # ~2 contacts per disc in a bonded packing
    # Compression dominates under 1 MPa; forces are N per metre of thickness, of the order
    # sigma * d = 1e6 * 1e-3 = 1e3 N/m.
    assert 1e2 < np.percentile(np.abs(fn), 90) < 1e4
    f = c["cell_data"]["force"]  # VTK vectors have three components; z is zero in 2D
    assert f.shape == (fn.size, 3) and not f[:, 2].any() and np.abs(f[:, :2]).max() > 0


def test_summary_reports_the_inertial_number(planar):
    _, s, _, _ = planar
    v = s["shear_velocity_m_per_s"]
    # The set one at sigma_n0; the measured one (at the applied normal stress) beside it.
    i_set = s["inertial_number_set"]
    assert i_set == pytest.approx(v * math.sqrt(2650.0 / SIGMA) / 10, rel=1e-12)
    assert i_set == pytest.approx(5e-5, rel=1e-12)
    assert s["inertial_number"] == pytest.approx(i_set, rel=0.02)


@pytest.mark.validation
def test_normalised_sections_keep_the_friction(tmp_path):
    # sj_sections = "joint_length": after consolidation the sections of the loaded contacts are
    # scaled to add up to the joint's length, and the joint consolidates again. Sections set the
    # joint's stiffness, not its strength: the planar joint still slides at mu sigma_n (5%, as
    # above) under the same servo (2%).
    law = {"sj_kn": "20 GPa/m", "sj_ks": "8 GPa/m", "sj_fric": MU, "sj_sections": "joint_length"}
    cfg = config(joint={"method": "cut", "law": law})
    s = run_shear(cfg, tmp_path, progress=False)
    h = pd.read_csv(tmp_path / "history.csv")
    # PFC's sections of a cut random packing over-cover the joint (1.23 times its length at
    # seating in the closure example; consolidated at 1 MPa more pairs carry): the factor is
    # below 1. Measured 0.682; the default ("disc") keeps 1.
    assert 0.5 < s["joint_section_scale"] < 1.0
    # Measured peak +2.4%, residual +0.2%.
    assert s["peak_shear_stress_pa"] == pytest.approx(MU * SIGMA, rel=0.05)
    assert s["residual_shear_stress_pa"] == pytest.approx(MU * SIGMA, rel=0.05)
    assert np.abs(h.normal_stress_pa - SIGMA).max() / SIGMA <= 0.02
