"""UCS test: run folder, elastic modulus against the deformability method, Poisson's ratio
against the stiffness ratio, strength against bond strength, rate and time step sensitivity; on
the fast tier's 12 x 24 mm specimen and, in the validation tier, the 20 x 40 mm one."""

import json

import numpy as np
import pandas as pd
import pytest
from reports import check_report
from specimens import SIZES, build, copy, material, packing, sizes

from jointlab.lab.platen.ucs import UCSConfig, compress, run_ucs, summarize


def config(size, **kw):
    base = dict(
        specimen=packing(**SIZES[size]),
        material=material(),
        loading={"strain_rate": 1.0, "sample_every": 100},
    )
    return UCSConfig(**{**base, **kw})


@pytest.fixture(scope="module", params=sizes())
def size(request):
    return request.param


@pytest.fixture(scope="module")
def spec(size):
    return build(SIZES[size])


def ucs(spec, cfg):
    s = copy(spec)
    run = compress(cfg, s, progress=False)
    return summarize(cfg, s, run), run


def test_run_folder(size, tmp_path):
    out = tmp_path / "ucs"
    s = run_ucs(config(size), out, progress=False)
    for name in [
        "config.toml",
        "provenance.json",
        "history.csv",
        "history.parquet",
        "cracks.csv",
        "summary.json",
        "report.html",
        "stress_strain.png",
        "crack_map.png",
        "particles.pvd",
    ]:
        assert (out / name).is_file(), name
    summary = json.loads((out / "summary.json").read_text())
    for key in [
        "ucs_pa",
        "young_modulus_pa",
        "poisson_ratio",
        "cracks_tension",
        "cracks_shear",
        "porosity",
        "particles",
        "inertial_number",
    ]:
        assert key in summary
    assert summary["ucs_pa"] == pytest.approx(s["ucs_pa"])
    h = pd.read_csv(out / "history.csv")
    assert h["axial_stress_pa"].max() == pytest.approx(s["ucs_pa"])
    assert (h["axial_strain"].diff().dropna() > 0).all()  # the platens only close
    assert s["inertial_number"] < 1e-3
    assert s["cracks_tension"] + s["cracks_shear"] > 0  # the specimen failed by cracking
    assert 0.0 < s["poisson_ratio"] < 0.5
    # The share of time inside the engine is reported (a timing, so not asserted on).
    assert 0.0 < s["engine_fraction"] <= 1.0
    check_report(out, "ucs", "strain_rate = ")


def test_modulus_scales_with_the_effective_modulus(size):
    """Deformability method: every contact stiffness is proportional to its effective modulus,
    so doubling the linear and bond moduli together doubles all stiffnesses and, for the same
    geometry, the specimen's modulus. The test makes the two runs similar in every respect, so
    that nothing but that proportionality is left:
    - genesis runs under density scaling, where scaling every stiffness and force by the same
      factor leaves the motion unchanged: doubling the locked-in stress with the moduli gives
      the same packing (with independent packings the modulus of 740 discs scatters by ~5%);
    - the seating stress is doubled too, and the strain rate raised by sqrt(2): with true
      masses the response time scales as sqrt(m / k), and the automatic time step with it, so
      both runs take the same steps in the same dimensionless time.
    Strengths are raised so nothing breaks. The ratio must then be 2 up to rounding carried
    through ~1e4 steps and the seating servo's stopping point: 1e-3."""
    strong = dict(pb_ten=1e9, pb_coh=1e9)
    stop = {"max_strain": 2e-3, "min_strain": 1e-3}
    s1 = build(SIZES[size], strong)
    s2 = build(dict(SIZES[size], isotropic_stress=2e5), dict(strong, emod=2e9, pb_emod=2e9))
    # Same packing, as argued above.
    np.testing.assert_allclose(s1.world.positions, s2.world.positions, rtol=0, atol=1e-9)
    e1, _ = ucs(s1, config(size, material=material(**strong), stop=stop))
    loading2 = {"strain_rate": 2**0.5, "sample_every": 100, "seating_stress": 2e4}
    e2, _ = ucs(
        s2,
        config(
            size, material=material(**strong, emod=2e9, pb_emod=2e9), stop=stop, loading=loading2
        ),
    )
    # Measured 2.0000 (2.0007 on the specimen growth alone made, before the genesis seated the
    # 1.2% floaters it left: docs/specimen.md step 7); 2.000006 on the small specimen.
    assert e2["young_modulus_pa"] / e1["young_modulus_pa"] == pytest.approx(2.0, rel=1e-3)


def test_poisson_rises_with_the_stiffness_ratio(size):
    """A larger kn/ks (bond and linear part) resists shear less, so the specimen bulges more
    (Potyondy & Cundall 2004, Fig. 9): nu(kratio 3) > nu(kratio 1)."""
    strong = dict(pb_ten=1e9, pb_coh=1e9)
    stop = {"max_strain": 2e-3, "min_strain": 1e-3}
    nus = []
    for k in (1.0, 3.0):
        m = dict(strong, kratio=k, pb_kratio=k)
        s, _ = ucs(build(SIZES[size], m), config(size, material=material(**m), stop=stop))
        nus.append(s["poisson_ratio"])
    # Measured on the small specimen: 0.142 and 0.265.
    assert nus[1] > nus[0] + 0.05, nus


def test_strength_grows_with_bond_strength(size, spec):
    # Doubling tensile strength and cohesion: measured x1.87 (x1.84 before the floater fallback;
    # the peak is set by bond failures, so it scales almost with the strengths; friction on
    # broken contacts does not); x2.37 on the small specimen.
    weak, _ = ucs(spec, config(size))
    s2 = build(SIZES[size], dict(pb_ten=8e6, pb_coh=8e6))
    strong, _ = ucs(s2, config(size, material=material(pb_ten=8e6, pb_coh=8e6)))
    assert strong["ucs_pa"] > 1.5 * weak["ucs_pa"]


def test_rate_and_timestep_sensitivity(size, spec):
    """Halving the loading rate or the time step must not change UCS much: measured on this
    specimen, -0.75% and +0.02% (-0.43% and +0.11% before the floater fallback; +0.02% and
    +0.05% on the small one; at I ~ 1e-5 the test is quasi-static; what is left is which bond
    happens to break first in a small brittle specimen). Bound: 2%."""
    base, _ = ucs(spec, config(size))
    slow, _ = ucs(spec, config(size, loading={"strain_rate": 0.5, "sample_every": 200}))
    half = copy(spec)
    half.world.set_timestep(None, 0.4)
    cfg = config(size)
    s_half = summarize(cfg, half, compress(cfg, half, progress=False))
    for other in (slow, s_half):
        assert other["ucs_pa"] == pytest.approx(base["ucs_pa"], rel=0.02)
