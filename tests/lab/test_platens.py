"""The platen loop on a specimen whose stiffness is known by hand."""

import numpy as np
import pytest

from jointlab.engine import World
from jointlab.lab.platen.analysis import PostPeakStop, secant_at_fraction
from jointlab.lab.platen.platens import LateralGauge, drive_platens


def column_lattice(nx=5, ny=10, r=1e-3, kn=1e7):
    """nx columns of ny equal touching discs between two platens (same kn). Each column is a
    chain of ny - 1 disc-disc springs and 2 disc-platen springs in series:
    1 / K = (ny + 1) / kn. Stress = nx K delta / W with W = 2 r nx, strain = delta / H with
    H = 2 r ny, so the specimen's modulus is E = K ny = kn ny / (ny + 1) (N/m per m = Pa)."""
    j, i = np.divmod(np.arange(nx * ny), nx)
    pos = np.column_stack([(2 * i + 1) * r, (2 * j + 1) * r])
    w = World(pos, np.full(nx * ny, r), 2650.0, local_damping=0.7)
    w.define_law("rock", "linear", kn=kn, ks=kn / 2, fric=0.5)
    w.set_default_law("rock")
    width, height = 2 * r * nx, 2 * r * ny
    bottom = w.add_wall((-width, 0.0), (2 * width, 0.0), "rock")
    top = w.add_wall((-width, height), (2 * width, height), "rock")
    return w, bottom, top, width, height, kn * ny / (ny + 1)


def test_column_lattice_modulus():
    w, bottom, top, width, height, e_theory = column_lattice()
    gauge = LateralGauge(w, 0.25 * height, 0.75 * height)
    run = drive_platens(
        w,
        top=top,
        bottom=bottom,
        velocity=1e-4,
        length0=height,
        stress_per_force=1 / width,
        stop=PostPeakStop(max_strain=1e-3, min_strain=5e-4),
        sample_every=200,
        max_steps=200_000,
        lateral=gauge,
    )
    assert run.stop_reason.startswith("strain limit")
    eps, sig = run.array("axial_strain"), run.array("axial_stress_pa")
    e50, _, _ = secant_at_fraction(eps, sig, 0.5)
    # Quasi-static loading: the platens close by 1e-4 of the wave speed's worth per step, so
    # the inertial lag of the chain is far below 1%; the wall contacts start touching at zero
    # overlap like the disc contacts, so the series formula holds from the first step.
    assert e50 == pytest.approx(e_theory, rel=1e-2)
    # A square lattice loaded along its columns has no lateral expansion.
    assert np.abs(run.array("lateral_strain")).max() < 1e-9
    assert run.array("cracks_tension").max() == 0  # nothing bonded, nothing breaks
    assert run.engine_seconds <= run.wall_seconds


def test_bad_loop_arguments():
    w, bottom, top, width, height, _ = column_lattice(nx=2, ny=3)
    kw = dict(
        top=top,
        bottom=bottom,
        length0=height,
        stress_per_force=1 / width,
        stop=PostPeakStop(),
        max_steps=10,
    )
    with pytest.raises(ValueError, match="velocity"):
        drive_platens(w, velocity=0.0, sample_every=1, **kw)
    with pytest.raises(ValueError, match="sample_every"):
        drive_platens(w, velocity=1e-3, sample_every=0, **kw)
