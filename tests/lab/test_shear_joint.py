"""Lab-scale checks of a sheared joint made by shear box genesis (validation tier): non-unified
particle sizes (the improved shear box genesis study: a ratio of mean radii above 2.3) steady
the number of contacts across; joint-side checking keeps a planar mortar joint from locking."""

import numpy as np
import pandas as pd
import pytest
from shear_configs import MEAN_DIAMETER, MU_SIGMA, config, mortar_config

from jointlab.lab.shear.run import run_shear
from jointlab.results.vtk import read_pvd, read_vtp

pytestmark = pytest.mark.validation


def contact_fluctuation(h: pd.DataFrame) -> float:
    """Coefficient of variation of the number of contacts across the joint about its linear
    trend, after 0.5 mm of slip (past the peak; the trend, ~3 contacts per mm, is the joint
    closing as its contacts turn over, docs/shear.md, not the fluctuation the improved shear box
    genesis study means)."""
    x = h[h.shear_displacement_m > 0.5e-3]
    u, c = x.shear_displacement_m.to_numpy(), x.joint_contacts.to_numpy(float)
    residual = c - np.polyval(np.polyfit(u, c, 1), u)
    return float(residual.std() / c.mean())


def run(tmp_path, name, **sizes):
    cfg = config(
        specimen={"width": "30 mm", "height": "20 mm", "r_min": "0.4 mm", "r_max": "0.48 mm"},
        joint={
            "method": "shear_box",
            # PFC's formulation, explicitly (the incremental closure, unloaded contacts): the
            # check and its measured numbers were made in it, and its contact trend is that
            # closure's closing (contact_fluctuation).
            "law": {
                "sj_kn": "20 GPa/m",
                "sj_ks": "8 GPa/m",
                "sj_fric": 0.5,
                "sj_formulation": "pfc",
            },
            **sizes,
        },
        box={"moving": "upper"},
        # Four times the default rate keeps the pair of runs near 40 s; the contact count is a
        # geometric quantity, insensitive to it.
        shearing={"displacement": "3 mm", "inertial_number": 2e-4, "circles": 0},
    )
    run_shear(cfg, tmp_path / name, progress=False)
    return pd.read_csv(tmp_path / name / "history.csv")


def test_non_unified_sizes_steady_the_contacts_across(tmp_path):
    equal = run(tmp_path, "equal")
    # Upper block 1.0-1.2 mm, lower 0.4-0.48 mm: ratio of mean radii 2.5.
    mixed = run(
        tmp_path,
        "mixed",
        upper={"r_min": "1.0 mm", "r_max": "1.2 mm"},
        lower={"r_min": "0.4 mm", "r_max": "0.48 mm"},
    )
    cv_equal, cv_mixed = contact_fluctuation(equal), contact_fluctuation(mixed)
    # Equal sizes on both sides meet and part in step, one diameter of slip apart. Measured:
    # cv 0.104 with equal sizes, 0.056 with the ratio 2.5 (0.54 times). The check asks for a
    # clear reduction, a ratio below 0.8.
    assert cv_mixed < 0.8 * cv_equal, (cv_mixed, cv_equal)
    assert cv_equal > 0.02  # there is a fluctuation to reduce
    assert (equal.joint_contacts_other == 0).all() and (mixed.joint_contacts_other == 0).all()
    # The shear stress, a sum over those contacts, steadies with them.
    tail = slice(len(equal) // 4, None)
    assert mixed.shear_stress_pa[tail].std() / mixed.shear_stress_pa[tail].mean() < (
        equal.shear_stress_pa[tail].std() / equal.shear_stress_pa[tail].mean()
    )


def mortar_run(tmp_path, name, checking: bool):
    # PFC's unloaded start, explicitly: the side-checking contrast and its numbers below were
    # measured with it. The same joint with the default mobilised start slides at mu sigma_n
    # (tests/lab/test_shear_mobilised.py); side checking is what these runs are about.
    cfg = mortar_config({"sj_shear_start": "unloaded"}, checking=checking)
    summary = run_shear(cfg, tmp_path / name, progress=False)
    return summary, pd.read_csv(tmp_path / name / "history.csv"), tmp_path / name


@pytest.fixture(scope="module")
def mortar(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("mortar")
    return mortar_run(tmp, "checked", True), mortar_run(tmp, "unchecked", False)


def test_no_interlocking_with_joint_side_checking(mortar):
    (s, h, _), _ = mortar
    x = h[h.shear_displacement_m > 1e-3]
    ratio = x.shear_stress_pa / MU_SIGMA
    # The band, stated: 0.35-0.9 mu sigma_n once sliding. Measured over the 11 mm: 0.40-0.70,
    # mean 0.54, std 0.08. It sits below mu sigma_n because contacts turn over before their
    # shear force is mobilised: at ks = 4.5 GPa/m a contact needs mu sigma_c / ks ~ 2 mm of
    # slip to reach its friction limit (sigma_c ~ 15 MPa on the ~45% of the joint in
    # contact), longer than it lives (docs/shear.md). No spikes above mu sigma_n: no locking.
    assert 0.35 <= ratio.min() and ratio.max() <= 0.9, (ratio.min(), ratio.max())
    # Every contact across is the joint's smooth joint, at every sample.
    assert (h.joint_contacts_other == 0).all() and (h.joint_contacts > 0).all()
    # No bond breaks anywhere (so none near the joint).
    assert s["cracks_tension"] + s["cracks_shear"] == 0
    # The joint does not sink into itself: the blocks stay apart by more than their closure
    # (measured 31 um of contraction at most over the 11 mm; a disc is 1100 um across).
    assert h.normal_displacement_m.min() > -0.1 * MEAN_DIAMETER


def test_no_disc_crosses_the_profile(mortar):
    (_, _, folder), _ = mortar
    snaps = read_pvd(folder / "particles.pvd")
    end = read_vtp(folder / [f for _, f in snaps if "end" in f][0])
    y = end["points"][:, 1]
    upper = (end["point_data"]["joint_sides"] & 1).astype(bool)
    # The joint line is the lower block's surface, y = 8 mm (mid-height; the lower half is
    # fixed). After ten diameters of slip every disc centre is still on its recorded side.
    level = 8e-3
    assert upper.sum() > 100 and (~upper).sum() > 100
    assert y[upper].min() > level and y[~upper].max() < level


def test_without_side_checking_the_joint_locks(mortar):
    (s_on, _, _), (s_off, h, _) = mortar
    x = h[h.shear_displacement_m > 1e-3]
    ratio = x.shear_stress_pa / MU_SIGMA
    # Contacts that form across as ordinary rock contacts bond nothing but interlock: stress
    # spikes well above mu sigma_n (measured 1.66 over the 11 mm) and asperities of the
    # packing shear off (411 cracks against none).
    assert ratio.max() > 1.2
    assert (h.joint_contacts_other > 0).any()
    assert s_off["cracks_tension"] + s_off["cracks_shear"] > 50
    assert s_off["peak_shear_stress_pa"] > 1.5 * s_on["peak_shear_stress_pa"]
