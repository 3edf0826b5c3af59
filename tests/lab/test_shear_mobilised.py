"""The smooth joint's mobilised start (``sj_shear_start = "mobilised"``, the default where
sj_ks > 0; docs/shear.md "Known limits"): the improved shear box genesis study's planar mortar
joint of test_shear_joint.py at 7 MPa, whose contacts part before they are mobilised without it
(tau 0.45-0.74 mu sigma_n; test_shear_joint.py runs it so), slides at mu sigma_n with it, still
without interlocking."""

import pandas as pd
import pytest
from shear_configs import MEAN_DIAMETER, MU_SIGMA, mortar_config

from jointlab.lab.shear.run import run_shear

pytestmark = pytest.mark.validation  # an 11 mm shear of 560 discs


@pytest.fixture(scope="module")
def mobilised(tmp_path_factory):
    out = tmp_path_factory.mktemp("mobilised") / "run"
    cfg = mortar_config()  # the defaults: the geometric closure, the mobilised start
    summary = run_shear(cfg, out, progress=False)
    return summary, pd.read_csv(out / "history.csv")


def test_a_soft_joint_slides_at_mu_sigma_n(mobilised):
    s, h = mobilised
    ratio = h[h.shear_displacement_m > 1e-3].shear_stress_pa / MU_SIGMA
    # Measured over the 11 mm: mean 1.0006, band 0.920-1.084, std 0.039 (without the option:
    # mean 0.590, band 0.455-0.742, so both checks fail without it). Pairs in the entry half of
    # their window hold at least the joint's mobilisation and the others slip at mu Fn, so the
    # contacts' shear sum is mu sigma_n; what departs from it is the ramp's lateral force
    # (conservative: zero over a contact's life) and the contact turnover. The run is
    # deterministic; the tolerances are for another packing (a change in genesis): the samples'
    # std 0.039 over ~6 contact lifetimes (11 mm / ~1.6 mm) gives a standard error of ~0.016 on
    # the mean, and 3% is about two of those. The band: +-15%, below the 1.2 at which the locking
    # joint of test_shear_joint.py spikes.
    assert ratio.mean() == pytest.approx(1.0, abs=0.03), ratio.mean()
    assert 0.85 <= ratio.min() and ratio.max() <= 1.15, (ratio.min(), ratio.max())


def test_the_mobilised_joint_still_does_not_interlock(mobilised):
    s, h = mobilised
    # As test_no_interlocking_with_joint_side_checking: only the joint's contacts across, no
    # bond breaks, no sinking (measured -30 um, as without the option).
    assert (h.joint_contacts_other == 0).all() and (h.joint_contacts > 0).all()
    assert s["cracks_tension"] + s["cracks_shear"] == 0
    assert h.normal_displacement_m.min() > -0.1 * MEAN_DIAMETER
    assert s["joint_shear_start"] == "mobilised"
