"""Direct shear of a 20 deg saw-tooth joint at low normal stress: CNL against Patton and the
dilation rate tan(i); CNS against sigma_n0 + k_cns delta_n. On the fast tier's 20 x 12 mm box
(two teeth) and, in the validation tier, on the 30 x 20 mm one (three)."""

import math

import numpy as np
import pandas as pd
import pytest
from shear_configs import BOXES, boxes, config

from jointlab.lab.shear.run import run_shear

ANGLE, SIGMA0, MU = 20.0, 0.2e6, 0.5


def sawtooth(box: str, **normal):
    return config(
        specimen=BOXES[box],
        joint={
            "method": "cut",
            # A stiff joint: every smooth joint that forms while the halves slide starts from
            # no force, so the joint closes by about sigma / (kn phi) each time its contacts
            # are replaced (phi: the share of the joint length in contact). At 20 GPa/m that
            # took the dilation rate from tan(20) = 0.364 down to 0.29; at 200 GPa/m to 0.354.
            "law": {"sj_kn": "200 GPa/m", "sj_ks": "8 GPa/m", "sj_fric": MU},
            "profile": {"kind": "sawtooth", "angle": ANGLE, "base": "10 mm"},
        },
        # Strong bonds: the asperities must stay intact at 0.2 MPa (Patton's first line).
        material={"pb_ten": "20 MPa", "pb_coh": "20 MPa"},
        normal={"stress": SIGMA0, **normal},
        # 0.01 m/s, the CNS roughness study's shear velocity: I = 1.2e-4 at 0.2 MPa.
        shearing={"displacement": "1.0 mm", "velocity": "0.01 m/s", "circles": 0},
    )


@pytest.fixture(scope="module", params=boxes())
def cnl(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(f"saw_cnl_{request.param}")
    s = run_shear(sawtooth(request.param), out, progress=False)
    return s, pd.read_csv(out / "history.csv")


@pytest.fixture(scope="module", params=boxes())
def cns(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(f"saw_cns_{request.param}")
    s = run_shear(sawtooth(request.param, k_cns="1 GPa/m"), out, progress=False)
    return s, pd.read_csv(out / "history.csv")


def test_peak_follows_patton(cnl):
    s, _ = cnl
    patton = SIGMA0 * math.tan(math.atan(MU) + math.radians(ANGLE))
    assert s["patton_peak_shear_stress_at_sigma_n0_pa"] == pytest.approx(patton, rel=1e-12)
    # CNL: the criterion at the normal stress of the peak differs only by the servo's error.
    assert s["patton_peak_shear_stress_pa"] == pytest.approx(
        s["normal_stress_at_peak_pa"] / SIGMA0 * patton, rel=1e-12
    )
    # Within 15% of Patton (measured +4.8%; +5.2% in the small box). No bond breaks: the teeth
    # stay intact.
    assert s["peak_shear_stress_pa"] == pytest.approx(patton, rel=0.15)
    assert s["cracks_tension"] + s["cracks_shear"] == 0


def test_dilation_rate_is_tan_i_while_sliding_up(cnl):
    _, h = cnl
    # Past the elastic rise the upper block slides up the 5 mm long tooth faces.
    up = h[h.shear_displacement_m > 0.3e-3]
    slope = np.polyfit(up.shear_displacement_m, up.normal_displacement_m, 1)[0]
    # Measured 0.354 against tan(20) = 0.364 (0.356 in the small box): the contact turnover
    # costs ~sigma / (kn phi) per disc diameter of slip (0.2 MPa / (200 GPa/m x 0.4) = 2.5 um
    # per mm, under 1% of the rise) and the teeth compress a little as the shear load grows;
    # 10% holds both.
    assert slope == pytest.approx(math.tan(math.radians(ANGLE)), rel=0.10)


def test_cns_normal_stress_follows_the_stiffness(cns):
    s, h = cns
    k = 1e9
    expected = SIGMA0 + k * h.normal_displacement_m
    span = np.ptp(h.normal_stress_pa)
    # Dilating 0.3 mm at 1 GPa/m raises sigma_n by ~0.3 MPa: more than doubles it.
    assert span > 0.2e6
    # Within 2% of the range throughout (measured 1.5%; 1.06% in the small box).
    assert np.max(np.abs(h.normal_stress_pa - expected)) <= 0.02 * span
    assert s["boundary_condition"] == "CNS" and s["k_cns_pa_per_m"] == k
    # The CNS peak is far above the CNL one: the normal stress grew with the dilation.
    assert s["peak_shear_stress_pa"] > 2 * SIGMA0 * math.tan(math.atan(MU) + math.radians(ANGLE))


@pytest.mark.validation
def test_geometric_closure_keeps_a_soft_joint_dilating(tmp_path):
    # The same teeth made by shear box genesis with a soft joint (20 GPa/m): in the incremental
    # mode the contact turnover closes it (measured dilation rate 0.253), in the geometric mode
    # a pair that meets sideways carries its share at once (measured 0.352; the sampled peak
    # +12.5% over Patton, remeasured 2026-12-17: the stress past 0.3 mm averages +0.8% with a
    # standard deviation of 6.4% of Patton, and the peak is its largest swing). Same 10% and
    # 15% as above.
    cfg = config(
        joint={
            "method": "shear_box",
            "law": {
                "sj_kn": "20 GPa/m",
                "sj_ks": "8 GPa/m",
                "sj_fric": MU,
                "sj_closure": "geometric",
            },
            "profile": {"kind": "sawtooth", "angle": ANGLE, "base": "10 mm"},
        },
        material={"pb_ten": "20 MPa", "pb_coh": "20 MPa"},
        normal={"stress": SIGMA0},
        shearing={"displacement": "1.0 mm", "velocity": "0.01 m/s", "circles": 0},
    )
    s = run_shear(cfg, tmp_path / "geo", progress=False)
    h = pd.read_csv(tmp_path / "geo" / "history.csv")
    up = h[h.shear_displacement_m > 0.3e-3]
    slope = np.polyfit(up.shear_displacement_m, up.normal_displacement_m, 1)[0]
    assert slope == pytest.approx(math.tan(math.radians(ANGLE)), rel=0.10)
    patton = SIGMA0 * math.tan(math.atan(MU) + math.radians(ANGLE))
    assert s["peak_shear_stress_pa"] == pytest.approx(patton, rel=0.15)
    assert s["cracks_tension"] + s["cracks_shear"] == 0
