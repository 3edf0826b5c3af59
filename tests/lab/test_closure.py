"""Joint closure test: the measured stress-closure curve, the closure limit, unloading, the run
folder and the command line. The aligned rows (320 discs) run in the fast tier; the example's
random cut joint (557 discs) in the validation tier.

What the measurement should give (lab/closure/theory.py): every contact across the joint
carries A_i sigma_law(delta_i), A_i = 2 min(r1, r2). The closure gauge reads the blocks'
displacement at the centres of the discs on the joint surface, with the blocks' own strain
removed by its fit, so for blocks that approach rigidly each contact's closure is the gauge's
closure D less the gap it had to close first, and the platen stress is
sigma(D) = sum_i A_i sigma_law(D - D_i) / L. Where the contact sections tile the joint
(sum A_i = L) and no gap closes, that is the set law itself: two aligned rows of equal discs.
A cut random packing has sum A_i / L = 1.2-1.3 at the start with PFC's sections; the section
normalisation (sj_sections = "joint_length", set in the example) scales them to exactly 1 at the
seated state. Pairs still close gaps as it loads, so its curve follows the rigid-block sum and is
stiffer than the set law. In the geometric closure (the default) a pair's closure is the blocks'
approach since the cut whenever it meets, and a pair at a gap carries its share as it comes within
reach (lab/closure/theory.GeometricRigidBlockClosure); test_geometric_rigid_block_sum_by_hand
checks that sum, test_rigid_block_sum_by_hand PFC's incremental one.
"""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from pydantic import ValidationError

from jointlab.cli import main
from jointlab.engine import World
from jointlab.errors import JointlabError
from jointlab.lab.closure.run import ClosureConfig, ClosureLoading, load_closure
from jointlab.lab.closure.theory import (
    GeometricRigidBlockClosure,
    RigidBlockClosure,
    calibrate_micro_law,
    law_closure,
    law_stress,
    rigid_block_closure,
)
from jointlab.specimen import MaterialConfig, PackingConfig
from jointlab.specimen.genesis import Specimen
from jointlab.specimen.joint_config import JointConfig, SmoothJointConfig
from jointlab.specimen.jointed import JointedSpecimen
from jointlab.specimen.joints import cut_joint

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "closure_quick.toml"
# The improved shear box genesis study's Table 4.
LAW = SmoothJointConfig(
    sj_ks=0.0,
    sj_fric=0.7,
    sj_bb_kini="6 GPa/m",
    sj_bb_vm="0.397 mm",
    sj_bb_kwall="100 GPa/m",
    sj_bb_dmax="0.3 mm",
    sj_sections="joint_length",
)
SIGMA_DMAX = 6e9 * 0.3e-3 / (1 - 0.3 / 0.397)  # 7.367 MPa: the law reaches d_max here
# Strong bonds: the closure test is about the joint, the rock must not crack.
MATERIAL = MaterialConfig(emod=1e9, pb_emod=1e9, pb_ten=50e6, pb_coh=50e6, pb_fa=30)
R = 0.5e-3
# The measured closure is compared where it is above 10% of the peak stress's: below that a
# closure of a few microns is compared, where the platens' start-up wobble alone is a few %.
COMPARE_FROM = 0.1
# 3% for the random joint, which is 1-1.5% more compliant than rigid blocks: the
# rock around its few loaded contacts compresses locally, more than the blocks' mean strain.
TOL = 0.03
# The aligned rows close exactly as the law says; all that is left is the lag of a 20 mm/s
# loading (0.02% measured). 0.5% still catches a gauge that reads the closure at the joint
# plane instead of the surface discs' centres (1.5% low at 10 MPa: the strain over 2R).
LATTICE_TOL = 0.005


def lattice(nx: int, ny: int, *, shift: float = 0.0, walls: bool = True, law=LAW):
    """A square lattice of equal touching discs of radius R, bonded, with a horizontal joint
    between the two middle rows; the upper block shifted right by `shift` (m) and one disc
    shorter when shifted, so that it stays inside the box. Returns a JointedSpecimen."""
    width, height = 2 * R * nx, 2 * R * ny
    pos = []
    for j in range(ny):
        upper = j >= ny // 2
        n = nx - 1 if upper and shift else nx
        for i in range(n):
            pos.append(((2 * i + 1) * R + (shift if upper else 0.0), (2 * j + 1) * R))
    pos = np.array(pos)
    packing = PackingConfig(width=width, height=height, r_min=0.99 * R, r_max=R, porosity=0.2)
    w = World(pos, np.full(len(pos), R), packing.density, np.zeros(len(pos), dtype=np.int64))
    MATERIAL.rock_law().define(w, "rock")
    MATERIAL.platen_law().define(w, "platen")
    w.set_default_law("rock")
    ids = {}
    if walls:
        corners = [(0, 0), (width, 0), (width, height), (0, height)]
        for k, name in enumerate(("bottom", "right", "top", "left")):
            ids[name] = w.add_wall(corners[k], corners[(k + 1) % 4], "platen")
    bonds = w.install_bonds("rock", 1e-3 * R)
    spec = Specimen(
        world=w,
        shape="rectangle",
        width=width,
        height=height,
        diameter=None,
        area=width * height,
        walls=ids,
        groups={0: "rock"},
        porosity=1 - np.pi / 4,
        particles=len(pos),
        bonds=bonds,
        floating_fraction=0.0,
        isotropic_stress_pa=0.0,
        stress_tensor_pa=np.zeros((2, 2)),
        seed=0,
        seconds=0.0,
        genesis_friction=0.0,
        genesis_steps=0,
        r_min=R,
        r_max=R,
        packing=packing,
        material=MATERIAL,
    )
    poly = np.array([[0.0, height / 2], [width / 2, height / 2], [width, height / 2]])
    j = cut_joint(spec, poly, law)
    upper = ((w.joint_sides >> j) & 1).astype(bool)
    return JointedSpecimen(spec, j, poly, upper, JointConfig(method="cut", law=law))


def test_rigid_block_sum_by_hand():
    # PFC's incremental closure. Aligned rows: 12 pairs of section 2R = 1 mm over a 12 mm
    # joint, all touching: phi = 1 and the sum is the set law itself.
    law = LAW.model_copy(update={"sj_closure": "incremental"})
    js = lattice(12, 4, walls=False, law=law)
    rb = rigid_block_closure(js.world, js.polyline, js.upper, law, js.length)
    assert isinstance(rb, RigidBlockClosure)
    assert rb.area_fraction == pytest.approx(1.0, rel=1e-12)
    d = np.array([1e-5, 1e-4, 0.25e-3, 0.32e-3])
    np.testing.assert_allclose(rb.stress(d), law_stress(LAW, d), rtol=1e-12)
    np.testing.assert_allclose(rb.closure(law_stress(LAW, d)), d, rtol=1e-9)
    # Upper row shifted by R: each of its 11 discs sits on two lower ones at dx = +-R, which
    # touch once the blocks have approached by g = 2R - sqrt(4R^2 - R^2) = 2R (1 - sqrt(3)/2)
    # (134 um); then sigma = 22 x 2R x sigma_law(D - g) / 12 mm. Nothing touches at the start.
    js = lattice(12, 4, shift=R, walls=False, law=law)
    rb = rigid_block_closure(js.world, js.polyline, js.upper, law, js.length)
    g = 2 * R * (1 - np.sqrt(3) / 2)
    assert rb.area_fraction == 0.0
    assert rb.stress(g - 1e-6) == 0.0
    for extra in (1e-5, 1e-4, 0.31e-3):
        want = 22 * 2 * R * float(law_stress(LAW, extra)) / 12e-3
        assert rb.stress(g + extra) == pytest.approx(want, rel=1e-9)


def test_geometric_rigid_block_sum_by_hand():
    # The geometric closure (the default), the joint's reference the lattice as cut. Aligned
    # rows: every pair's extent overlap and offset are 0 at the cut, so an approach D closes
    # each by D and the sum is the set law, as in the incremental closure.
    js = lattice(12, 4, walls=False)
    ref = js.world.joint_reference(js.joint)
    assert ref.shape == (js.world.positions.shape[0], 2)
    rb = rigid_block_closure(js.world, js.polyline, js.upper, LAW, js.length, 1.0, ref)
    assert isinstance(rb, GeometricRigidBlockClosure) and rb.referenced
    assert rb.area_fraction == pytest.approx(1.0, rel=1e-12)
    d = np.array([1e-5, 1e-4, 0.25e-3, 0.32e-3])
    np.testing.assert_allclose(rb.stress(d), law_stress(LAW, d), rtol=1e-12)
    np.testing.assert_allclose(rb.closure(law_stress(LAW, d)), d, rtol=1e-9)
    # Shifted by R: the pairs at dx = +-R have extent overlap 2R - 2R = 0 at the cut, so their
    # closure is the approach D itself, not D less the gap g = 2R (1 - sqrt(3)/2) they close
    # first: once touching, sigma = 22 x 2R x sigma_law(D) / 12 mm. Before, within their reach
    # 0.05 R (25 um) of touching, they carry the share W = u^2 (3 - 2u), u = 1 + s / reach
    # (s the discs' overlap, negative): W = 1/2 where the gap is half the reach, at
    # D = 2R - sqrt((2R + reach / 2)^2 - R^2); beyond the reach, nothing.
    js = lattice(12, 4, shift=R, walls=False)
    ref = js.world.joint_reference(js.joint)
    rb = rigid_block_closure(js.world, js.polyline, js.upper, LAW, js.length, 1.0, ref)
    g = 2 * R * (1 - np.sqrt(3) / 2)
    reach = 0.05 * R
    assert rb.area_fraction == 0.0
    assert rb.stress(2 * R - np.sqrt((2 * R + reach) ** 2 - R**2) - 1e-7) == 0.0
    half = 2 * R - np.sqrt((2 * R + reach / 2) ** 2 - R**2)
    want_half = 0.5 * 22 * 2 * R * float(law_stress(LAW, half)) / 12e-3
    assert rb.stress(half) == pytest.approx(want_half, rel=1e-9)
    for extra in (1e-5, 1e-4, 0.15e-3):
        want = 22 * 2 * R * float(law_stress(LAW, g + extra)) / 12e-3
        assert rb.stress(g + extra) == pytest.approx(want, rel=1e-9)


def test_calibration_keeps_the_set_law_where_the_contacts_tile_the_joint():
    # Aligned rows: the rigid-block sum is the set law itself (test above), so the micro law
    # that makes the joint follow the set law is the set law. The fit starts there and its
    # residual is round-off; 1e-9 is far above the bisection's 2^-60 and far below any change.
    js = lattice(12, 4, walls=False)
    stresses = np.linspace(0.5e6, 5e6, 10)
    ref = js.world.joint_reference(js.joint)
    micro, residual = calibrate_micro_law(
        js.world, js.polyline, js.upper, LAW, js.length, 1.0, stresses, 0.0, ref
    )
    assert micro.sj_bb_kini == pytest.approx(LAW.sj_bb_kini, rel=1e-9)
    assert micro.sj_bb_vm == pytest.approx(LAW.sj_bb_vm, rel=1e-9)
    assert (micro.sj_bb_kwall, micro.sj_bb_dmax) == (LAW.sj_bb_kwall, LAW.sj_bb_dmax)
    assert np.abs(residual).max() < 1e-9


def test_calibration_needs_a_barton_bandis_joint():
    js = lattice(12, 4, walls=False)
    linear = SmoothJointConfig(sj_kn="6 GPa/m", sj_ks=0.0, sj_fric=0.7)
    with pytest.raises(JointlabError, match="Barton-Bandis"):
        calibrate_micro_law(js.world, js.polyline, js.upper, linear, js.length, 1.0, [1e6], 0.0)


def _branches(h: pd.DataFrame, cycle: int):
    c = h[h.cycle == cycle]
    return c[c.branch == 1], c[c.branch == -1]


def _closure_on(branch: pd.DataFrame, stress: np.ndarray) -> np.ndarray:
    order = np.argsort(branch.joint_normal_stress_pa.to_numpy())
    s = branch.joint_normal_stress_pa.to_numpy()[order]
    return np.interp(stress, s, branch.joint_closure_m.to_numpy()[order])


def test_aligned_rows_follow_the_set_law_and_its_closure_limit():
    # 20 x 16 discs, loaded to 10 MPa (past the 7.37 MPa at which the law reaches d_max) and
    # unloaded, twice, at 20 mm/s per platen (inertial number 6e-5).
    js = lattice(20, 16)
    res = load_closure(
        js, ClosureLoading(target_stress="10 MPa", velocity="20 mm/s", cycles=2), progress=False
    )
    h = pd.DataFrame(res.history.columns)
    assert res.expected.area_fraction == pytest.approx(1.0, rel=1e-12)
    assert set(h.joint_contacts) == {20}  # no pair across closes a gap: only the 20 columns
    load, unload = _branches(h, 1)
    s, d = load.joint_normal_stress_pa.to_numpy(), load.joint_closure_m.to_numpy()
    assert s.max() > 1.3 * SIGMA_DMAX
    m = s >= COMPARE_FROM * s.max()
    # The set law's closure from the seated stress on, which is where the gauge starts.
    want = law_closure(LAW, s[m]) - law_closure(LAW, res.start_stress)
    dev = d[m] / want - 1
    assert np.abs(dev).max() < LATTICE_TOL, f"worst deviation {dev[np.argmax(np.abs(dev))]:.3%}"
    # The closure limit: up to the stress at which the law reaches d_max the closure stays
    # below it; beyond, it grows only by the joint-wall stiffness (100 GPa/m: 27 um more at
    # 10 MPa), never towards the hyperbola's asymptote V_m = 0.397 mm.
    assert d[s <= SIGMA_DMAX].max() <= 0.3e-3
    assert h.joint_closure_m.max() <= (0.3e-3 + (s.max() - SIGMA_DMAX) / 100e9) * (1 + TOL)
    assert h.engine_max_closure_m.max() < 0.34e-3
    # The law is elastic (closure absolute, no friction with sj_ks = 0), so unloading and the
    # second cycle retrace the first loading.
    for cycle in (1, 2):
        load_c, unload_c = _branches(h, cycle)
        su = unload_c.joint_normal_stress_pa.to_numpy()
        k = su >= COMPARE_FROM * s.max()
        back = unload_c.joint_closure_m.to_numpy()[k] / _closure_on(load, su[k]) - 1
        assert np.abs(back).max() < TOL
    assert abs(h.joint_closure_m.iloc[-1]) < 0.01 * d.max()


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """The example through the command line: a 557-disc cut specimen, planar joint, Table 4,
    5 MPa, two cycles."""
    out = tmp_path_factory.mktemp("closure") / "run"
    code = _cli(["closure", str(EXAMPLE), "--out", str(out), "--quiet"])
    assert code == 0
    return out


def _cli(argv) -> int:
    try:
        main(argv)
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else 1
    return 0


@pytest.mark.validation
def test_random_cut_joint_follows_its_contacts(quick_run):
    h = pd.read_csv(quick_run / "history.csv")
    summary = json.loads((quick_run / "summary.json").read_text())
    load, _ = _branches(h, 1)
    s, d = load.joint_normal_stress_pa.to_numpy(), load.joint_closure_m.to_numpy()
    # Against the rigid-block sum over this joint's own contacts
    # (test_geometric_rigid_block_sum_by_hand checks that sum): within 3% over the loaded range.
    assert abs(summary["rigid_block_max_deviation_fraction"]) < TOL
    # Sections normalised (sj_sections = "joint_length", set in the example): the PFC sections
    # of the pairs loaded at the seated start add up to more than the joint, a disc row
    # touching across more than once per diameter; in the geometric closure the pairs within
    # their reach (0.05 r) of touching count too (measured 1.404 times the joint, factor 0.712;
    # PFC's incremental closure counts only those touching: 1.234, 0.810). The factor makes
    # them exactly 1, so the initial stiffness is the set k_ini (measured 5.97 GPa/m, -0.5%;
    # within the 3% asked of the joint).
    assert 1 / 1.55 < summary["joint_section_scale"] < 1 / 1.25
    assert summary["joint_area_fraction"] == pytest.approx(1.0, rel=1e-9)
    assert summary["initial_normal_stiffness_pa_per_m"] == pytest.approx(6e9, rel=TOL)
    # The set law itself is still missed, by the pairs that close a gap as the joint loads
    # (42 contacts across at the start, 52 at 5 MPa): each adds its section as it comes within
    # reach, so the curve is stiffer than the law. Measured in the geometric closure: the
    # closure is up to 10.4% below the set law's, which the rigid-block sum over this joint's
    # pairs predicts to 0.44% (PFC's incremental closure: 6.8-11.3% below, predicted to 1.0%).
    # Asserted as measured, 3-15% below (the 3% asked of the set law is not met, and is not
    # loosened: the band says the normalised joint is no longer 14-24% off).
    assert summary["joint_contacts_peak"] > summary["joint_contacts_start"]
    m = s >= COMPARE_FROM * s.max()
    ratio = d[m] / (law_closure(LAW, s[m]) - law_closure(LAW, summary["seated_normal_stress_pa"]))
    assert np.all(ratio < 0.97) and np.all(ratio > 0.85)
    assert summary["set_law_max_deviation_fraction"] == pytest.approx(ratio.min() - 1, abs=1e-9)
    # Closure limit and unloading, as for the aligned rows.
    assert h.joint_closure_m.max() <= 0.3e-3 and h.engine_max_closure_m.max() <= 0.3e-3
    for cycle in (1, 2):
        _, unload = _branches(h, cycle)
        su = unload.joint_normal_stress_pa.to_numpy()
        k = su >= COMPARE_FROM * s.max()
        back = unload.joint_closure_m.to_numpy()[k] / _closure_on(load, su[k]) - 1
        assert np.abs(back).max() < TOL
    assert abs(summary["residual_closure_m"]) < 0.02 * summary["max_closure_m"]
    assert summary["cracks_tension"] + summary["cracks_shear"] == 0
    assert summary["inertial_number"] < 1e-3


@pytest.fixture(scope="module")
def calibrated_run(tmp_path_factory):
    """The quick example with the joint calibrated (loading.calibrate_joint)."""
    folder = tmp_path_factory.mktemp("calibrated")
    path = folder / "calibrated.toml"
    text = EXAMPLE.read_text()
    assert "\n# calibrate_joint = true" in text
    path.write_text(text.replace("\n# calibrate_joint = true", "\ncalibrate_joint = true"))
    assert _cli(["closure", str(path), "--out", str(folder / "run"), "--quiet"]) == 0
    return folder / "run"


@pytest.mark.validation
def test_calibrated_random_joint_follows_the_set_law(calibrated_run):
    h = pd.read_csv(calibrated_run / "history.csv")
    summary = json.loads((calibrated_run / "summary.json").read_text())
    load, _ = _branches(h, 1)
    s, d = load.joint_normal_stress_pa.to_numpy(), load.joint_closure_m.to_numpy()
    # The contacts' k_ini and V_m are fitted so that this joint's rigid-block sum follows the
    # set hyperbola (its gap pairs that close as it loads included). Measured in the geometric
    # closure: micro k_ini 5.33 GPa/m and V_m 0.419 mm (-11%, +5% from the set 6 GPa/m,
    # 0.397 mm: the softer start makes up for the pairs that join in, the larger V_m for their
    # stiffening), the fit's own largest difference 1.61% (incremental: 5.17 GPa/m, 0.420 mm,
    # 1.29%).
    assert summary["calibrated_joint"] is True
    assert 0.7 * 6e9 < summary["micro_sj_bb_kini_pa_per_m"] < 6e9
    assert 0.397e-3 < summary["micro_sj_bb_vm_m"] < 1.3 * 0.397e-3
    assert abs(summary["calibration_max_deviation_fraction"]) < 0.02
    # The 3% check, met this way: the measured closure is within 3% of the set law's over
    # the loaded range (measured +1.66% at most, the rigid-block sum followed to 0.43%;
    # incremental: +1.70%, the fit's 1.29% plus 0.87% by which the rock's local compression
    # makes the joint more compliant than rigid blocks).
    m = s >= COMPARE_FROM * s.max()
    ratio = d[m] / (law_closure(LAW, s[m]) - law_closure(LAW, summary["seated_normal_stress_pa"]))
    assert np.abs(ratio - 1).max() < TOL, ratio
    assert summary["set_law_max_deviation_fraction"] == pytest.approx(
        ratio[np.argmax(np.abs(ratio - 1))] - 1, abs=1e-9
    )
    assert abs(summary["rigid_block_max_deviation_fraction"]) < TOL
    # Below 10% of the peak the calibrated joint is softer than the set law: its initial
    # stiffness is the micro k_ini's share, not k_ini (measured 5.22 GPa/m).
    assert summary["initial_normal_stiffness_pa_per_m"] < 6e9
    assert h.joint_closure_m.max() <= 0.3e-3 and h.engine_max_closure_m.max() <= 0.3e-3


@pytest.mark.validation
def test_run_folder_holds_the_files_and_plots(quick_run):
    for name in (
        "config.toml",
        "provenance.json",
        "history.csv",
        "history.parquet",
        "summary.json",
        "closure.png",
        "platens.png",
        "report.html",
    ):
        assert (quick_run / name).is_file(), name
    h = pd.read_parquet(quick_run / "history.parquet")
    for col in (
        "normal_stress_pa",
        "joint_normal_stress_pa",
        "joint_closure_m",
        "platen_displacement_m",
        "engine_closure_m",
        "cycle",
        "step",
    ):
        assert col in h.columns, col
    assert sorted(set(h.cycle)) == [1, 2] and sorted(set(h.branch)) == [-1, 1]
    # The platens close by more than the joint: the rock's compression is in theirs only.
    assert h.platen_displacement_m.max() > 1.2 * h.joint_closure_m.max()
    summary = json.loads((quick_run / "summary.json").read_text())
    for key in ("bb_fit_kini_pa_per_m", "bb_fit_vm_m", "bb_fit_kini_difference_fraction"):
        assert np.isfinite(summary[key]), key
    assert "closure.png" in (quick_run / "report.html").read_text()


def test_bad_input_exits_2_naming_the_field(tmp_path, capsys):
    text = EXAMPLE.read_text()
    cases = {
        "missing": (None, "not found"),
        "typo": (text.replace("cycles = 2", "cycles = 2\ncycels = 2"), "loading.cycels"),
        "negative": (text.replace('"5 MPa"', '"-5 MPa"'), "loading.target_stress"),
        "zero": (text.replace('"5 MPa"', "0"), "loading.target_stress"),
        "below_seating": (text.replace('"5 MPa"', '"1 kPa"'), "target_stress"),
        "calibrate_linear": (
            text.replace("# calibrate_joint = true", "calibrate_joint = true")
            .replace('sj_bb_kini = "6 GPa/m"', 'sj_kn = "6 GPa/m"')
            .replace('sj_bb_vm = "0.397 mm"\n', "")
            .replace('sj_bb_kwall = "100 GPa/m"\n', "")
            .replace('sj_bb_dmax = "0.3 mm"\n', ""),
            "calibrate_joint",
        ),
    }
    for name, (body, needle) in cases.items():
        path = tmp_path / f"{name}.toml"
        if body is not None:
            path.write_text(body)
        code = _cli(["closure", str(path), "--out", str(tmp_path / name)])
        err = capsys.readouterr().err
        assert code == 2, name
        assert needle in err and "Traceback" not in err, (name, err)
        assert len(err.strip().splitlines()) <= 2


def test_rate_is_velocity_or_strain_rate():
    assert ClosureLoading(target_stress="1 MPa").platen_velocity(0.02) == pytest.approx(5e-3)
    assert ClosureLoading(target_stress="1 MPa", velocity="1 mm/s").platen_velocity(1) == 1e-3
    with pytest.raises(ValidationError, match="not both"):
        ClosureLoading(target_stress="1 MPa", velocity="1 mm/s", strain_rate=1)
    with pytest.raises(ValidationError, match="joint"):
        ClosureConfig.model_validate(
            {"specimen": {}, "material": {}, "loading": {"target_stress": 1e6}}
        )
