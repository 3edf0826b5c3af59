"""Specimen genesis: porosity, floaters, locked-in stress, determinism,
regions, disc shape and config errors, on specimens of a few hundred to ~1000 discs.

Material: E = 1 GPa (linear and bond), so the locked-in 0.1 MPa overlaps discs by ~1e-4 r and
changes the porosity by ~1e-4, far inside the 0.005 tolerance.
"""

import math

import numpy as np
import pytest
from pydantic import ValidationError

from jointlab.errors import JointlabError
from jointlab.specimen import MaterialConfig, PackingConfig, Region, build_specimen
from jointlab.specimen.packing import morton_order, polygon_segments

MAT = MaterialConfig(emod=1e9, pb_emod=1e9, pb_ten=4e6, pb_coh=4e6, pb_fa=30)
SIGMA0 = 1e5


def packing(**kw):
    base = dict(
        width=0.04, height=0.04, r_min=0.0005, r_max=0.00083, isotropic_stress=SIGMA0, seed=1
    )
    return PackingConfig(**{**base, **kw})


@pytest.fixture(scope="module")
def spec():
    return build_specimen(packing(), MAT)


@pytest.mark.validation
def test_porosity_on_target(spec):
    r = spec.world.radii
    porosity = 1 - np.sum(np.pi * r * r) / (0.04 * 0.04)
    assert porosity == pytest.approx(spec.porosity, abs=1e-12)
    assert abs(porosity - 0.16) <= 0.005
    assert spec.particles == len(spec.world) > 800


@pytest.mark.validation
def test_no_floaters(spec):
    n = len(spec.world)
    c = spec.world.contacts()
    cw = spec.world.contacts(walls=True)
    have = np.bincount(c["a"], minlength=n) + np.bincount(c["b"], minlength=n)
    have += np.bincount(cw["b"], minlength=n)
    frac = np.mean(have < 3)
    assert frac == spec.floating_fraction
    assert frac <= 0.001


@pytest.mark.validation
def test_isotropic_stress_from_the_walls(spec):
    # Independent of the Love average the genesis steers by: in equilibrium the container's
    # average stress equals the wall reactions per length. sigma_xx from the side walls'
    # horizontal forces over the height, sigma_yy from the bottom/top over the width. The
    # residual unbalanced force (ratio 1e-3) allows about 1% between the two measures; the
    # packing checks ask 5% of the target, which both must meet.
    f = spec.world.wall_forces
    wl = spec.walls
    sxx = (abs(f[wl["left"], 0]) + abs(f[wl["right"], 0])) / 2 / 0.04
    syy = (abs(f[wl["bottom"], 1]) + abs(f[wl["top"], 1])) / 2 / 0.04
    mean_walls = (sxx + syy) / 2
    assert abs(spec.isotropic_stress_pa - SIGMA0) <= 0.05 * SIGMA0
    assert abs(mean_walls - SIGMA0) <= 0.05 * SIGMA0
    # Isotropic: a frictionless genesis with fixed walls gives sxx ~ syy (within 15%: a
    # 1k-disc packing's force network is coarse).
    assert abs(sxx - syy) <= 0.15 * mean_walls


@pytest.mark.validation
def test_bonded_and_ready(spec):
    w = spec.world
    intact, installed = w.bond_counts()
    assert intact == installed == spec.bonds
    # Every touching pair is bonded (the gap tolerance adds only near-touching ones).
    assert spec.bonds >= len(w.contacts()["a"])
    assert set(spec.walls) == {"bottom", "right", "top", "left"}
    assert w.num_walls == 4
    assert np.all(w.velocities == 0.0)


def small(**kw):
    # ~230 discs, 15 across: the walls loosen such a packing to ~0.17 (the frictionless limit
    # is ~0.164 at 1k discs), so these specimens, used for determinism, ask for 0.17.
    return packing(width=0.02, height=0.02, **{"porosity": 0.17, **kw})


def test_same_seed_same_specimen_any_threads():
    a = build_specimen(small(seed=7), MAT, threads=1)
    b = build_specimen(small(seed=7), MAT, threads=2)
    c = build_specimen(small(seed=8), MAT, threads=1)
    assert np.array_equal(a.world.positions, b.world.positions)
    assert np.array_equal(a.world.radii, b.world.radii)
    assert a.bonds == b.bonds
    assert a.world.state_checksum() == b.world.state_checksum()
    assert a.particles != c.particles or not np.array_equal(a.world.positions, c.world.positions)


@pytest.mark.validation
def test_regions_get_their_own_sizes():
    # The soft gypsum joint study's layers: coarse discs above and below a fine middle band
    # (radius ratio 2).
    fine = (0.00025, 0.0004)
    cfg = packing(
        width=0.03,
        height=0.03,
        r_min=0.0005,
        r_max=0.0008,
        regions=[Region(name="middle", y_min=0.01, y_max=0.02, r_min=fine[0], r_max=fine[1])],
    )
    s = build_specimen(cfg, MAT)
    assert s.groups == {0: "base", 1: "middle", 2: "base"}
    g = s.world.groups
    r = s.world.radii
    # Radii stay in their band's range up to the genesis' uniform scalings: the area fix of
    # radii_and_groups (1 +- ~1/sqrt(N)), the stress installation and floater growth (< 3%).
    mid = r[g == 1]
    assert fine[0] * 0.97 <= mid.min() and mid.max() <= fine[1] * 1.2
    coarse = r[g != 1]
    assert 0.0005 * 0.97 <= coarse.min() and coarse.max() <= 0.0008 * 1.2
    # Fine discs are ~4x more numerous per area than coarse ones (mean area ratio
    # (0.5^2+0.5*0.8+0.8^2)/(0.25^2+0.25*0.4+0.4^2) = 3.9), the middle band a third of it.
    assert 1.5 < mid.size / coarse.size < 2.5
    assert abs(s.porosity - 0.16) <= 0.005


@pytest.mark.validation
def test_disc_specimen():
    cfg = PackingConfig(
        shape="disc", diameter=0.045, r_min=0.0005, r_max=0.00083, isotropic_stress=SIGMA0
    )
    s = build_specimen(cfg, MAT)
    m = polygon_segments(0.045, 0.0005)
    assert len(s.walls["ring"]) == m == s.world.num_walls
    x = s.world.positions
    assert np.all(np.hypot(x[:, 0] - 0.0225, x[:, 1] - 0.0225) + s.world.radii < 0.0225 * 1.002)
    assert abs(s.porosity - 0.16) <= 0.005
    assert abs(s.isotropic_stress_pa - SIGMA0) <= 0.05 * SIGMA0
    assert s.bonds > 0


def test_polygon_is_round_on_the_disc_scale():
    m = polygon_segments(0.05, 0.00025)
    bulge = 0.025 * (1 / math.cos(math.pi / m) - 1)
    assert bulge <= 0.05 * 0.00025


def test_morton_keeps_neighbours_close():
    rng = np.random.default_rng(0)
    p = rng.uniform(0, 1, (4000, 2))
    o = morton_order(p, 1.0, 1.0)
    # Random order: consecutive discs are ~0.52 apart on average; along a Z curve of 4000
    # points the typical step is ~1/sqrt(4000) = 0.016 with rare long jumps.
    assert np.mean(np.hypot(*np.diff(p[o], axis=0).T)) < 0.05
    assert sorted(o) == list(range(4000))


@pytest.mark.parametrize(
    "kw, field",
    [
        (dict(porosity=0.0), "porosity"),
        (dict(porosity=1.2), "porosity"),
        (dict(r_min=0.001, r_max=0.0005), "r_min"),
        (dict(radius_min=0.001), "radius_min"),
        (dict(isotropic_stress="-1 MPa"), "isotropic_stress"),
    ],
)
def test_bad_packing(kw, field):
    with pytest.raises(ValidationError) as e:
        packing(**kw)
    assert e.value.error_count() == 1
    assert field in str(e.value)


@pytest.mark.parametrize(
    "kw, field",
    [
        (dict(pb_ten="-2 MPa"), "pb_ten"),
        (dict(pb_coh=-1.0), "pb_coh"),
        (dict(pb_mcf=1.5), "pb_mcf"),
        (dict(emod="0 GPa"), "emod"),
        (dict(pb_emod_typo=1.0), "pb_emod_typo"),
    ],
)
def test_bad_material(kw, field):
    with pytest.raises(ValidationError) as e:
        MaterialConfig(**kw)
    assert e.value.error_count() == 1
    assert field in str(e.value)


def test_units_and_unreachable_porosity():
    cfg = packing(r_min="0.5 mm", r_max="0.83 mm", width="4 cm", height="4 cm")
    assert cfg.r_min == pytest.approx(5e-4) and cfg.width == pytest.approx(0.04)
    # A frictionless genesis cannot go much denser than ~0.16 at a small stress.
    with pytest.raises(JointlabError, match="porosity"):
        build_specimen(small(porosity=0.10), MAT)
