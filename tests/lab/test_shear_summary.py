"""How a direct shear summary reads a history, on made-up histories (no engine run): the
pre-peak dilation angle, the criteria at the normal stress of the peak under CNS, a peak at the
last sample."""

import math

import numpy as np
import pandas as pd
import pytest
from shear_configs import config

from jointlab.lab.shear.results import cautions, peak_dilation_angle_deg, summarize
from jointlab.theory.patton import patton_peak_shear_strength


def test_dilation_angle_is_the_climb_before_the_peak():
    # A joint climbing at +4 deg up to its peak at 1 mm, then dropping off the asperity at -17
    # deg: a window centred on the peak reads the drop (once -16.6 deg for a +4 deg climb).
    u = np.linspace(0.0, 2e-3, 401)
    k = 200
    dn = np.where(u <= u[k], u * math.tan(math.radians(4.0)), 0.0)
    dn[k + 1 :] = dn[k] - (u[k + 1 :] - u[k]) * math.tan(math.radians(17.0))
    assert peak_dilation_angle_deg(u, dn, k) == pytest.approx(4.0, rel=1e-9)
    # Noise of a few um does not turn it: the fit takes every sample of its window.
    rng = np.random.default_rng(1)
    noisy = dn + rng.normal(0.0, 0.5e-6, dn.size)
    assert peak_dilation_angle_deg(u, noisy, k) == pytest.approx(4.0, abs=0.5)
    # A peak at the first sample has nothing before it.
    assert math.isnan(peak_dilation_angle_deg(u, dn, 0))


class Cracked:
    """What summarize asks an engine world: 3 intact bonds of 10 installed, 2 cracks."""

    def crack_counts(self):
        return 1, 1

    def bond_counts(self):
        return 3, 10


def _state():
    return {
        "specimen": {
            "particles": 200,
            "porosity": 0.17,
            "bonds": 10,
            "seconds": 1.0,
            "radius_min_m": 4e-4,
            "radius_max_m": 6.6e-4,
        },
        "wall_seconds": 2.0,
        "joint_section_scale": 1.0,
        "joint_length_m": 0.02,
        "consolidation_steps": 1000,
        "steps": 4000,
        "stop_reason": "shear displacement reached",
        "shear_seconds": 1.0,
        "engine_seconds": 0.9,
    }


def _history(u, tau, sn, dn):
    return pd.DataFrame(
        {
            "time_s": u / 1e-2,
            "shear_displacement_m": u,
            "shear_stress_pa": tau,
            "normal_stress_pa": sn,
            "normal_stress_target_pa": sn,
            "normal_displacement_m": dn,
            "particles_lost": np.zeros(len(u), dtype=int),
        }
    )


SAWTOOTH = {"profile": {"kind": "sawtooth", "angle": 10, "base": "10 mm"}}


def test_cns_criteria_at_the_normal_stress_of_the_peak():
    cfg = config(joint=SAWTOOTH, normal={"stress": "1 MPa", "k_cns": "1 GPa/m"})
    u = np.linspace(1e-6, 1e-3, 101)
    dn = u * math.tan(math.radians(10.0))
    sn = 1e6 + 1e9 * dn  # CNS: the joint's dilation raised the normal stress by 18% at 1 mm
    tau = np.where(u < 0.8e-3, sn * math.tan(math.radians(36.0)) * u / 0.8e-3, 0.6e6)
    s = summarize(cfg, _history(u, tau, sn, dn), _state(), Cracked())
    k = int(np.argmax(tau))
    phi_b = math.degrees(math.atan(0.5))
    expected = patton_peak_shear_strength(sn[k], phi_b_deg=phi_b, i_deg=10.0)
    assert s["normal_stress_at_peak_pa"] == sn[k] > 1.1e6
    assert s["patton_peak_shear_stress_pa"] == pytest.approx(expected, rel=1e-12)
    assert s["patton_peak_shear_stress_at_sigma_n0_pa"] == pytest.approx(
        patton_peak_shear_strength(1e6, phi_b_deg=phi_b, i_deg=10.0), rel=1e-12
    )
    assert s["patton_difference_percent"] == pytest.approx(
        100 * (tau[k] - expected) / expected, rel=1e-12
    )
    assert s["peak_dilation_angle_deg"] == pytest.approx(10.0, rel=1e-9)
    assert s["peak_at_end"] is False and cautions(s) == []
    # One definition of the bond counts: 2 cracks of the 5 bonds that could break (10
    # installed, 5 cut by the joint).
    assert (s["bonds"], s["bonds_cut_by_joint"], s["broken_bond_fraction"]) == (5, 5, 0.4)


def test_a_peak_at_the_last_sample_is_a_lower_bound():
    cfg = config()
    u = np.linspace(1e-6, 0.6e-3, 61)
    tau = 0.4e6 * u / u[-1]  # still rising when the run stopped
    s = summarize(cfg, _history(u, tau, np.full_like(u, 1e6), 0 * u), _state(), Cracked())
    assert s["peak_at_end"] is True
    assert "lower bound" in cautions(s)[0]
