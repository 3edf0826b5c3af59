"""Square granite specimens for the stiff-rock genesis tests: the granite defaults (E = 62 GPa)
at 0.1 MPa locked in (sigma0 / E = 1.6e-6), radii 0.25-0.415 mm, porosity 0.16, seed 1."""

import numpy as np

from jointlab.specimen import MaterialConfig, PackingConfig, build_specimen
from jointlab.specimen import stress as st


def granite_box(side: float, threads: int, **packing):
    """Build the square box of side `side` (m); `packing` overrides PackingConfig fields."""
    cfg = PackingConfig(
        width=side,
        height=side,
        r_min="0.25 mm",
        r_max="0.415 mm",
        porosity=0.16,
        isotropic_stress="0.1 MPa",
        seed=1,
        **packing,
    )
    return build_specimen(cfg, MaterialConfig(), threads=threads)


def assert_packing_checks(spec, sigma0: float = 1e5):
    """The packing checks: porosity within 0.005 of the 0.16 target, floating fraction
    (counted as the genesis counts it) at most 0.1%, mean isotropic stress within 5%."""
    assert abs(spec.porosity - 0.16) <= 0.005
    pp, pw = st.contact_counts(spec.world)
    assert np.mean(pp + pw < 3) == spec.floating_fraction <= 0.001
    assert abs(spec.isotropic_stress_pa - sigma0) <= 0.05 * sigma0
    assert spec.bonds > spec.particles


def assert_same_specimen(a, b):
    """The same discs, bonds and genesis steps, bit for bit."""
    np.testing.assert_array_equal(a.world.positions, b.world.positions)
    np.testing.assert_array_equal(a.world.radii, b.world.radii)
    assert (a.bonds, a.genesis_steps) == (b.bonds, b.genesis_steps)
