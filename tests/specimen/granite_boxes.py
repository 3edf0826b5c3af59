"""Square granite specimens for the stiff-rock genesis tests: the granite defaults (E = 62 GPa)
at 0.1 MPa locked in (sigma0 / E = 1.6e-6), radii 0.25-0.415 mm, porosity 0.16, seed 1."""

from jointlab.specimen import MaterialConfig, PackingConfig, build_specimen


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
