"""Shear box genesis packs like one packing: floaters, porosity and the locked-in
stress of the finished specimen, after the divider has gone and the upper block has been
seated on the lower one under the locked-in stress.

The planar 15 deg joint of tests/specimen/test_shear_box.py (24 x 18 mm, 0.3-0.5 mm discs in
both blocks, 698 discs, E = 1 GPa, 0.1 MPa locked in) with the packing's default porosity
tolerance (0.005) around 0.17 (one packing of these discs in this box jams at 0.166).

Every specimen here opts in to the genesis changes these numbers measure (docs/specimen.md,
"Floaters and seating"): 16 stress/floater alternations, floaters that ignore the divider's
contacts and count both blocks, and the seating after release. With the defaults the same
specimen has 9.0% floaters after release (tests/specimen/test_shear_box.py).
"""

import numpy as np
import pytest

from jointlab.specimen import MaterialConfig, PackingConfig
from jointlab.specimen import stress as st
from jointlab.specimen.joint_config import JointConfig
from jointlab.specimen.jointed import build_jointed_specimen

MAT = MaterialConfig(emod=1e9, pb_emod=1e9, pb_ten=4e6, pb_coh=4e6, pb_fa=30)
SIGMA0 = 1e5
PACKING = PackingConfig(
    width=0.024,
    height=0.018,
    r_min=0.0003,
    r_max=0.0005,
    isotropic_stress=SIGMA0,
    seed=2,
    porosity=0.17,
    floater_rounds=16,
)
JOINT = JointConfig(
    profile=dict(kind="planar", angle=15),
    law=dict(sj_kn="11.6 GPa/m", sj_ks="4.5 GPa/m", sj_fric=0.7),
    floaters_across_divider=True,
    seat_after_release=True,
)


@pytest.fixture(scope="module")
def js():
    return build_jointed_specimen(PACKING, MAT, JOINT)


@pytest.mark.validation
def test_porosity_within_the_packing_tolerance(js):
    # Measured 0.1673 (0.1757 before the divider's contacts stopped counting for floaters:
    # the discs along it now grow into its wall-loosened layer; 0.1693 while they grew
    # towards their own block only).
    assert abs(js.specimen.porosity - 0.17) <= 0.005


@pytest.mark.validation
def test_locked_in_stress_kept_after_release(js):
    # Before the seating the vertical stress relaxed into the gap between the blocks:
    # sigma_xx 54 kPa, sigma_yy 0.1 kPa. Seated: 92 / 99 kPa, mean 95.6 kPa; the packing checks ask
    # for the mean within 5% of the target.
    s = js.specimen.stress_tensor_pa
    assert abs(np.trace(s) / 2 - SIGMA0) <= 0.05 * SIGMA0
    assert s[1, 1] > 0.9 * SIGMA0


@pytest.mark.xfail(
    strict=True,
    reason="not met yet: 1 of 698 discs (0.14%) floats after release (0.1% asked); was 9.0%",
)
@pytest.mark.validation
def test_floaters_at_or_below_target(js):
    # Floaters counted as in genesis: touching or bonded contacts, walls included. Measured
    # 1 floater (3 when a floater grew towards its own block only: one along the joint, two
    # at the top and bottom walls that lost their wall contact when the divider went). The
    # one left is the top-left corner disc: it touches the left wall and one disc,
    # and the top wall stopped 10 nm (3e-5 r) above it when the seating's servo let go; its
    # next neighbour is 51 um away.
    pp, pw = st.contact_counts(js.world)
    frac = float(np.mean(pp + pw < 3))
    assert frac == js.specimen.floating_fraction
    assert frac <= PACKING.floating_max_fraction


def test_each_block_gets_its_own_material():
    # The improved shear box genesis study's Table 2: the upper block's rock differs from the lower
    # one's (5.9 / 5.2 GPa, kn/ks 1.57 / 1.4, strengths 23 / 21.8 MPa). Here on a small specimen (12
    # x 9 mm, ~170 discs): the upper block's in-block contacts use its own law ("rock_upper", after
    # rock, platen, joint and the divider's), the lower block's "rock", and every contact across is
    # the joint. The linear part's normal stiffness is the deformability method's, kn = 2 min(r) E /
    # (r_a + r_b): a contact's overlap / normal force per unit kn at its own E is the same in both
    # blocks only if each uses its own E; compared by the contacts' medians of Fn / (overlap 2
    # min(r) / (r_a + r_b)), which is E for the linear part (the bond part, installed at the
    # locked-in state, only adds what the seating changed).
    upper = dict(
        r_min=0.0003,
        r_max=0.0005,
        material=dict(emod="2 GPa", pb_emod="2 GPa", pb_ten="5 MPa", kratio=1.57),
    )
    joint = JOINT.model_copy(update={"upper": JointConfig(law=JOINT.law, upper=upper).upper})
    small = PACKING.model_copy(
        update={"width": 0.012, "height": 0.009, "porosity": 0.19, "porosity_tolerance": 0.02}
    )
    js = build_jointed_specimen(small, MAT, joint)
    w = js.world
    lower_mat, upper_mat = js.specimen.block_materials
    assert (lower_mat.emod, upper_mat.emod) == (1e9, 2e9)
    assert (upper_mat.pb_ten, upper_mat.kratio, upper_mat.pb_coh) == (5e6, 1.57, MAT.pb_coh)
    c = w.contacts()
    a, b, law = c["a"], c["b"], c["law"]
    up = js.upper
    assert np.all(law[up[a] & up[b]] == 4)
    assert np.all(law[~up[a] & ~up[b]] == 0)
    assert np.all(law[up[a] != up[b]] == 2)
    x, r = w.positions, w.radii
    overlap = r[a] + r[b] - np.hypot(*(x[b] - x[a]).T)
    e = c["normal_force"] / (overlap * 2 * np.minimum(r[a], r[b]) / (r[a] + r[b]))
    e_lower = np.median(e[(law == 0) & (overlap > 0)])
    e_upper = np.median(e[(law == 4) & (overlap > 0)])
    # Measured 1.02 and 1.90 GPa (ratio 1.85): the bond part's share, from the seating, is
    # not the same in both blocks; 10% separates 2 from 1 by far.
    assert e_upper / e_lower == pytest.approx(2.0, rel=0.1)
    # Bonds in both blocks.
    assert js.specimen.bonds == w.bond_counts()[1] > 0


def test_unknown_or_platen_keys_in_a_block_material():
    from pydantic import ValidationError

    law = JOINT.law
    with pytest.raises(ValidationError, match=r"upper\.material\.emodd"):
        JointConfig(law=law, upper=dict(r_min=3e-4, r_max=5e-4, material=dict(emodd=1e9)))
    with pytest.raises(ValidationError, match=r"material\.platen_fric: the platens touch both"):
        JointConfig(law=law, lower=dict(r_min=3e-4, r_max=5e-4, material=dict(platen_fric=0.1)))
    with pytest.raises(ValidationError, match=r"upper\.material\.pb_ten"):
        JointConfig(law=law, upper=dict(r_min=3e-4, r_max=5e-4, material=dict(pb_ten=-1)))


def test_opt_in_fields_default_off_and_checked():
    from pydantic import ValidationError

    # The defaults are the genesis the specimens were always made with (docs/specimen.md).
    default = JointConfig(law=JOINT.law)
    assert not default.floaters_across_divider and not default.seat_after_release
    assert PackingConfig(width=0.01, height=0.01, r_min=3e-4, r_max=5e-4).floater_rounds == 4
    with pytest.raises(ValidationError, match=r"joint\.seat_after_release needs method"):
        JointConfig(law=JOINT.law, method="cut", seat_after_release=True)
    with pytest.raises(ValidationError, match=r"floaters_across_divider needs method"):
        JointConfig(law=JOINT.law, method="cut", floaters_across_divider=True)
    with pytest.raises(ValidationError, match="floater_rounds"):
        PackingConfig(width=0.01, height=0.01, r_min=3e-4, r_max=5e-4, floater_rounds=0)
