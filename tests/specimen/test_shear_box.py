"""Shear box genesis (the improved shear box genesis study): the two blocks generated apart
against the profile, each with its radius range, bonded, then let go onto each other through
smooth joints. Compared with the cut method on the same packing.

Specimens: 24 x 18 mm, 650-700 discs, E = 1 GPa like tests/lab/specimens.py, 0.1 MPa locked
in. Porosity targets with the lab tests' wide tolerance (0.02): these tests are about the
joint, and shear box genesis jams looser than one packing (its temporary wall loosens the
discs along it: measured 0.176 for the planar joint against 0.166 for the same packing cut).
"""

import numpy as np
import pytest

from jointlab.engine import World
from jointlab.errors import JointlabError
from jointlab.specimen import MaterialConfig, PackingConfig, Region
from jointlab.specimen.divider import BLOCKS
from jointlab.specimen.interface import penetration
from jointlab.specimen.joint_config import JointConfig
from jointlab.specimen.jointed import build_jointed_specimen
from jointlab.specimen.joints import JointError, shear_box_divider

MAT = MaterialConfig(emod=1e9, pb_emod=1e9, pb_ten=4e6, pb_coh=4e6, pb_fa=30)
LAW = dict(sj_kn="11.6 GPa/m", sj_ks="4.5 GPa/m", sj_fric=0.7)  # shear box genesis study, Table 1
JOINT_LAW = 2  # rock 0, platen 1, joint 2
W, H = 0.024, 0.018
SIGMA0 = 1e5
# Non-unified sizes, the improved shear box genesis study's Table 2 lower range and an upper one
# whose mean radius is 2.5 times the lower's ((0.6 + 0.775) / (0.25 + 0.3) = 2.5; the study asks
# for > 2.3).
LOWER, UPPER = (0.00025, 0.0003), (0.0006, 0.000775)


def packing(**kw):
    base = dict(
        width=W,
        height=H,
        r_min=0.0003,
        r_max=0.0005,
        isotropic_stress=SIGMA0,
        seed=2,
        porosity=0.17,
        porosity_tolerance=0.02,
    )
    return PackingConfig(**{**base, **kw})


def joint(**kw):
    return JointConfig(**{"law": LAW, **kw})


# The sawtooth at 6 mm: the upper block's large discs get ~8 diameters of height (a block only
# ~6 of its discs thick jams near 0.21, and its stress installation then shrinks its discs by
# up to 5%, which measured 24 x 16 mm at mid-height).
SAWTOOTH = joint(
    profile=dict(kind="sawtooth", angle=20, count=4),
    level="6 mm",
    lower=dict(r_min=LOWER[0], r_max=LOWER[1]),
    upper=dict(r_min=UPPER[0], r_max=UPPER[1]),
)
# A planar joint inclined at 15 deg, both blocks with the packing's range (unified sizes).
PLANAR = joint(profile=dict(kind="planar", angle=15))


@pytest.fixture(scope="module")
def built():
    """The specimens every test looks at, built once: (sawtooth, planar, planar cut)."""
    saw = build_jointed_specimen(packing(seed=1, porosity=0.18), MAT, SAWTOOTH)
    planar = build_jointed_specimen(packing(), MAT, PLANAR)
    cut = build_jointed_specimen(packing(), MAT, PLANAR.model_copy(update={"method": "cut"}))
    return dict(sawtooth=saw, planar=planar, cut=cut)


@pytest.fixture(params=["sawtooth", "planar"])
def js(request, built):
    return built[request.param]


def above_profile(js):
    x, p = js.world.positions, js.polyline
    return x[:, 1] > np.interp(x[:, 0], p[:, 0], p[:, 1])


@pytest.mark.validation
def test_recorded_sides_match_the_blocks(js):
    # The engine's side record, the disc's position relative to the profile and the block it
    # was generated in are one and the same for every disc.
    assert np.array_equal(js.upper, above_profile(js))
    assert np.array_equal(js.world.groups == 1, js.upper)
    assert js.specimen.groups == {0: "lower", 1: "upper"}
    assert 0 < js.upper.sum() < len(js.world)
    # The joint is the profile across the whole width: from the left wall to the right one.
    assert js.polyline[0, 0] == 0.0 and js.polyline[-1, 0] == W
    assert js.length == W


@pytest.mark.validation
def test_shapes_of_the_profiles(built):
    saw, planar = built["sawtooth"].polyline, built["planar"].polyline
    # 4 teeth of 20 deg over 24 mm: 6 mm base, 3 mm * tan(20 deg) = 1.092 mm high, the mean
    # of its points at 6 mm; the planar joint rises by 24 mm * tan(15 deg) = 6.431 mm about
    # mid-height.
    assert len(saw) == 9
    assert np.ptp(saw[:, 1]) == pytest.approx(0.003 * np.tan(np.radians(20)), rel=1e-9)
    assert saw[:, 1].mean() == pytest.approx(0.006, rel=1e-9)
    assert planar[-1, 1] - planar[0, 1] == pytest.approx(W * np.tan(np.radians(15)), rel=1e-9)
    assert planar[:, 1].mean() == pytest.approx(H / 2, rel=1e-9)


def laws_across(world, upper):
    c = world.contacts()
    across = upper[c["a"]] != upper[c["b"]]
    return c["law"][across], c["law"][~across]


@pytest.mark.validation
def test_only_smooth_joints_across(js):
    # Right after genesis the blocks rest on each other at a few points only (the gap test
    # below); every one of those contacts is a smooth joint, and no other contact is.
    across, inside = laws_across(js.world, js.upper)
    assert across.size >= 1
    assert np.all(across == JOINT_LAW) and np.all(inside != JOINT_LAW)
    assert js.joint_bonds == 0  # the joint law has no strengths: an unbonded joint
    # Seated under 1 MPa by a servo on the top wall (as a shear test consolidates), the upper
    # block comes down onto the lower one by 0.17-0.21 mm: tens of contacts form across, and
    # joint-side checking makes every one a smooth joint; no side changes. (A bond may break
    # under a disc pressing from across: the first contacts carry ~3 MPa on this 4 MPa rock;
    # the planar specimen loses 1 of its 1245 bonds so, just under the joint.)
    w = World.from_bytes(js.world.to_bytes())
    servo = w.add_servo([js.specimen.walls["top"]], (0.0, -1.0), 1e6, area=W, vmax=0.1)
    for _ in range(100):
        w.cycle(500)
        if abs(w.servo(servo)["measured_stress"] - 1e6) < 0.02e6:
            break
    assert abs(w.servo(servo)["measured_stress"] - 1e6) < 0.02e6
    across, inside = laws_across(w, js.upper)
    assert across.size >= 15  # measured 34 (sawtooth), 31 (planar)
    assert np.all(across == JOINT_LAW) and np.all(inside != JOINT_LAW)
    assert np.array_equal(w.joint_sides & 1, js.upper)


@pytest.mark.validation
def test_no_bond_crosses_the_joint(built):
    # Pull the upper block straight up off the lower one (walls gone, every upper disc at
    # 0.5 m/s, the lower ones at rest). A bond across would break (a crack) or drag its
    # lower disc along; an unbonded smooth joint just opens. The blocks' own bonds see a
    # rigid motion and the release of 0.1 MPa (~1e-4 strain against 4 MPa strengths).
    js = built["sawtooth"]
    w = World.from_bytes(js.world.to_bytes())
    w.remove_walls(list(range(w.num_walls)))
    x0 = w.positions
    v = np.zeros((len(w), 2))
    v[js.upper, 1] = 0.5
    w.set_velocities(v)
    intact, installed = w.bond_counts()
    assert intact == installed == js.specimen.bonds
    lift = 2 * LOWER[1] * 1.2  # past the largest lower disc's diameter
    for _ in range(100):
        w.cycle(500)
        dy = w.positions[:, 1] - x0[:, 1]
        if dy[js.upper].min() > lift:
            break
    assert dy[js.upper].min() > lift
    c = w.contacts()
    assert not np.any(js.upper[c["a"]] != js.upper[c["b"]])
    assert w.bond_counts() == (intact, installed)
    assert w.crack_counts() == (0, 0)
    # The lower block only springs back from its locked-in stress, sigma0 / E ~ 1e-4 strain
    # or ~1 um over its half-width, and rings (released at once, twice the static motion and
    # no damping of a free body's rigid motion): measured 8 um. A disc dragged by a bond
    # would have moved by the lift, 720 um; the bound, 25 um (0.1 r_min), lies between.
    assert np.abs(w.positions[~js.upper] - x0[~js.upper]).max() < 0.1 * LOWER[0]


@pytest.mark.validation
def test_block_radius_ranges_are_their_own(built):
    js = built["sawtooth"]
    r = js.world.radii
    means = {}
    for name, (lo, hi), side in (("lower", LOWER, ~js.upper), ("upper", UPPER, js.upper)):
        rb = r[side]
        means[name] = rb.mean()
        # Radii are uniform in the block's range up to the genesis' scalings: the block's
        # area fix (1 +- ~1 / sqrt(N)), its stress installation (< 1%), and floater growth,
        # which the test bounds like test_specimen's regions (at most 20% for a few discs).
        assert rb.min() >= 0.97 * lo
        assert rb.max() <= 1.2 * hi
        assert np.mean(rb > 1.03 * hi) < 0.05
    # The improved shear box genesis study's non-unified generation: the blocks' mean radii differ
    # by the ratio asked for (2.5), up to the blocks' separate scalings (measured 2.48).
    assert means["upper"] / means["lower"] == pytest.approx(2.5, abs=0.05)
    # Each block holds the discs of its range that fill its own area at the target porosity:
    # N = round(A (1 - n) / (pi E[r^2])), E[r^2] = (a^2 + ab + b^2) / 3 (docs/specimen.md).
    areas = js.specimen.divider.block_areas(W, H)
    counts = ((~js.upper).sum(), js.upper.sum())
    for (a, b), area, n in zip((LOWER, UPPER), areas, counts, strict=True):
        mean_area = np.pi * (a * a + a * b + b * b) / 3
        assert n == round(area * (1 - js.specimen.packing.porosity) / mean_area)


@pytest.mark.validation
def test_porosity_of_the_specimen_and_its_blocks(js):
    s = js.specimen
    r = js.world.radii
    porosity = 1 - np.sum(np.pi * r * r) / (W * H)
    assert porosity == pytest.approx(s.porosity, abs=1e-12)
    assert abs(porosity - s.packing.porosity) <= s.packing.porosity_tolerance == 0.02
    # The blocks' porosities are those of their own areas and add up to the whole one.
    areas = js.specimen.divider.block_areas(W, H)
    assert areas.sum() == pytest.approx(W * H, rel=1e-12)
    solid = sum(a * (1 - js.block_porosity[k]) for k, a in zip(BLOCKS, areas, strict=True))
    assert 1 - solid / (W * H) == pytest.approx(porosity, abs=1e-12)
    summary = js.summary()
    assert summary["porosity_lower"] == js.block_porosity["lower"]
    assert summary["porosity_upper"] == js.block_porosity["upper"]


@pytest.mark.validation
def test_no_disc_reaches_past_the_profile(js, built):
    # The blocks were pressed against the profile as a wall: a disc reaches past it only by
    # (a) its overlap with that wall in genesis, ~sigma0 / E r = 1e-4 r, and (b) what the
    # contact it has across closes once the wall goes, which is at most the two blocks' free
    # elastic spring-back toward each other, sigma0 H / E_block (nothing else pushes them
    # together). Bound: E_block >= E_c / 4 (a 2D bonded packing's modulus is of the order of
    # its contacts', P&C 2004), so 0.1 MPa x 18 mm / 0.25 GPa = 7.2 um, 0.024-0.029 of the
    # smallest radii. Measured: 1.3 um (sawtooth, 0.005 r), 4.0 um (planar, 0.013 r). A cut
    # packing has discs straddling the profile (up to a whole radius, below).
    x, r = js.world.positions, js.world.radii
    pen = penetration(x, r, js.polyline)
    assert np.max(pen * r) < SIGMA0 * H / (MAT.emod / 4) + 1e-4 * r.max()
    cut = built["cut"]
    pen_cut = penetration(cut.world.positions, cut.world.radii, cut.polyline)
    assert pen_cut.max() > 0.5
    assert js.summary()["straddling_particles"] == 0
    # A cut along 24.8 mm of 0.3-0.5 mm discs passes ~30 discs: measured 30 straddle it.
    assert cut.summary()["straddling_particles"] >= 10


@pytest.mark.validation
def test_the_blocks_meet_at_a_few_points_with_a_gap_between(built):
    # Two packings made against a plane meet only where a disc of one happens to face a disc
    # of the other; elsewhere their surfaces, arcs of their discs, leave a gap of the order
    # of a disc radius. The cut specimen's blocks were one packing: contacts across about
    # every disc diameter. Measured: 1 contact (42 per m) and a 0.24 mm mean gap against 43
    # (1792 per m; 41 before the genesis seated the 2.9% floaters growth left in the cut
    # packing) and 0.14 mm. The lab's normal load closes the shear box's gap (seating,
    # above: ~1300-1400 contacts per m at 1 MPa).
    sb, cut = built["planar"].summary(), built["cut"].summary()
    assert sb["joint_contacts_per_m"] < 0.25 * cut["joint_contacts_per_m"]
    assert 0.2 * 0.0003 < sb["joint_gap_mean_m"] < 2 * 0.0005
    # Neither method lets the two blocks' discs overlap by more than a contact's overlap.
    assert sb["joint_gap_min_m"] > -1e-5 and cut["joint_gap_min_m"] > -1e-5


@pytest.mark.validation
def test_same_seed_same_specimen_whatever_the_threads(built):
    again = build_jointed_specimen(packing(), MAT, PLANAR, threads=2)
    first = built["planar"]
    assert again.world.state_checksum() == first.world.state_checksum()
    assert again.specimen.bonds == first.specimen.bonds
    assert np.array_equal(again.upper, first.upper)


# Bad joints fail before any genesis, with a JointError naming the field.


def test_profile_shorter_than_the_specimen():
    short = joint(profile=dict(kind="sawtooth", angle=20, base="5 mm", count=2))  # 10 mm
    with pytest.raises(JointError, match=r"joint\.profile: .*shorter than the specimen width"):
        build_jointed_specimen(packing(), MAT, short)


def test_profile_outside_the_specimen():
    with pytest.raises(JointError, match=r"joint\.profile: .*outside the specimen"):
        # The 15 deg plane rises 6.43 mm about its level: 11.8 to 18.2 mm at a 15 mm level.
        build_jointed_specimen(packing(), MAT, PLANAR.model_copy(update={"level": 0.015}))
    with pytest.raises(JointError, match=r"joint\.profile: .*cross the specimen"):
        shear_box_divider([[0.002, 0.008], [0.03, 0.008]], packing())


def test_self_intersecting_polyline():
    bowtie = [[0.0, 0.005], [0.024, 0.011], [0.024, 0.005], [0.0, 0.011]]
    with pytest.raises(JointError, match=r"joint\.profile: segments 0 and 2 .*intersect"):
        shear_box_divider(bowtie, packing())
    # One that only turns back cannot have a block above and one below either.
    hook = [[0.0, 0.008], [0.015, 0.008], [0.012, 0.009], [0.024, 0.009]]
    with pytest.raises(JointError, match=r"joint\.profile: x does not increase at point 2"):
        shear_box_divider(hook, packing())


def test_block_radius_range_too_large_for_its_block():
    # The sawtooth's mean (of its 9 points) is at 6 mm, so its peaks are 1.092 mm x 5/9 above
    # it and leave 18 - 6.607 = 11.39 mm of upper block: two 3 mm discs do not fit.
    big = SAWTOOTH.model_copy(update={"upper": SAWTOOTH.upper.model_copy(update={"r_max": 0.003})})
    with pytest.raises(JointError, match=r"joint\.upper\.r_max: 3 mm is too large .* 11\.39 mm"):
        build_jointed_specimen(packing(), MAT, big)
    # A block taking the packing's range names that field.
    with pytest.raises(JointError, match=r"packing\.r_max \(the lower block's range\)"):
        shear_box_divider([[0.0, 0.0015], [0.024, 0.0015]], packing())


def bb_law(dmax: str) -> dict:
    # The improved shear box genesis study's Table 4 Barton-Bandis closure, with a closure limit
    # (0.9 mm) that lets delta_max go past the discs' diameters here.
    return dict(
        LAW,
        sj_kn=None,
        sj_bb_kini="6 GPa/m",
        sj_bb_vm="0.9 mm",
        sj_bb_kwall="100 GPa/m",
        sj_bb_dmax=dmax,
    )


def test_maximum_closure_must_stay_below_the_smallest_disc_diameter():
    # docs/models/smooth_joint.md: a closure of a disc diameter lets discs pass through the
    # joint. The saw-tooth's lower block has the smallest discs, 0.25 mm (0.5 mm across).
    tooth = SAWTOOTH.model_copy(update={"law": JointConfig(law=bb_law("0.5 mm")).law})
    with pytest.raises(
        JointError,
        match=r"joint\.law\.sj_bb_dmax: 0\.5 mm is not below the smallest particle diameter, "
        r"0\.5 mm \(joint\.lower\.r_min\)",
    ):
        build_jointed_specimen(packing(), MAT, tooth)
    # Both blocks on the packing's range (0.3 mm) name the packing's field; the cut method too.
    with pytest.raises(JointError, match=r"0\.6 mm \(packing\.r_min, the lower block's\)"):
        build_jointed_specimen(packing(), MAT, joint(law=bb_law("0.7 mm")))
    with pytest.raises(JointError, match=r"0\.6 mm \(packing\.r_min\)"):
        build_jointed_specimen(packing(), MAT, joint(law=bb_law("0.6 mm"), method="cut"))
    # A region with smaller discs is the one named.
    fine = [Region(name="fine", y_min=0.0, y_max=0.004, r_min=0.0002, r_max=0.0003)]
    with pytest.raises(JointError, match=r"0\.4 mm \(packing\.regions 'fine' r_min\)"):
        build_jointed_specimen(
            packing(regions=fine), MAT, joint(law=bb_law("0.45 mm"), method="cut")
        )


def test_floater_seating_is_refused_with_the_divider():
    # Seating knows the container's walls, not the divider: refused, not silently replaced.
    with pytest.raises(JointlabError, match="floater_elimination"):
        build_jointed_specimen(packing(floater_elimination="seat"), MAT, PLANAR)


def test_regions_are_refused():
    regions = [Region(name="fine", y_min=0.0, y_max=0.004, r_min=0.0002, r_max=0.0003)]
    with pytest.raises(JointError, match=r"packing\.regions"):
        build_jointed_specimen(packing(regions=regions), MAT, PLANAR)


def test_a_bonded_joint_law_bonds_the_contacts_across():
    # A joint law with strengths is a bonded smooth joint: the joint contacts that touch get
    # bonds too (the cut's ~1 per disc diameter; a small packing, ~170 discs, suffices).
    bonded = PLANAR.model_copy(
        update={"method": "cut", "law": PLANAR.law.model_copy(update={"sj_ten": 1e6})}
    )
    js = build_jointed_specimen(packing(width=0.012, height=0.009), MAT, bonded)
    # The contacts across whose discs touch; in the geometric closure (the default) the
    # contacts across also hold unbonded pairs within their reach of touching (0.05 r).
    c = js.world.contacts()
    pos, r = js.world.positions, js.world.radii
    gap = np.hypot(*(pos[c["b"]] - pos[c["a"]]).T) - r[c["a"]] - r[c["b"]]
    across = js.upper[c["a"]] != js.upper[c["b"]]
    assert js.joint_bonds == int(np.sum(across & (gap < 0))) > 5
    assert js.contacts_across() == int(across.sum())
    reach = 0.05 * np.minimum(r[c["a"]], r[c["b"]])
    assert np.all(gap[across] < reach[across])
    # Installed: the rock's bonds (the cut then removed those across, without a crack) and the
    # joint's.
    intact, installed = js.world.bond_counts()
    assert installed == js.specimen.bonds + js.joint_bonds
    assert js.joint_bonds < intact < installed and js.world.crack_counts() == (0, 0)
