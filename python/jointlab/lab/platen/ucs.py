"""Uniaxial compressive strength (UCS) test (Potyondy & Cundall 2004, section 3).

A rectangular bonded specimen between two frictionless platens that close at a constant strain
rate; the side walls of the genesis box are removed. Reported: axial stress-strain, lateral
strain, the peak (UCS), Young's modulus (secant at 50% of the peak), Poisson's ratio (secant, at
the same point), crack counts by mode against strain. Compression positive.
"""

from __future__ import annotations

from pydantic import Field

from jointlab.lab.cracks import crack_summary
from jointlab.lab.platen.analysis import peak, poisson_at_strain, secant_at_fraction
from jointlab.lab.platen.common import (
    LoadingConfig,
    StopConfig,
    make_runner,
    progress_callback,
    quasi_static_check,
    run_stats,
    specimen_summary,
)
from jointlab.lab.platen.platens import LateralGauge, PlatenRun, drive_platens, seat_platens
from jointlab.lab.specimen_test import SpecimenTest
from jointlab.specimen import Specimen


class UCSConfig(SpecimenTest):
    loading: LoadingConfig = Field(default_factory=LoadingConfig)
    stop: StopConfig = Field(default_factory=StopConfig)


def load_platens_only(specimen: Specimen) -> tuple[int, int]:
    """Remove the genesis box's side walls; return the (top, bottom) platen indices."""
    w, walls = specimen.world, specimen.walls
    sides = sorted([walls["left"], walls["right"]])
    w.remove_walls(sides)

    def renumbered(i: int) -> int:
        return i - sum(1 for s in sides if s < i)

    return renumbered(walls["top"]), renumbered(walls["bottom"])


def compress(cfg: UCSConfig, specimen: Specimen, progress: bool | None = None) -> PlatenRun:
    """Run the loading stage on a generated specimen."""
    top, bottom = load_platens_only(specimen)
    h, wd = specimen.height, specimen.width
    v = 0.5 * cfg.loading.strain_rate * h
    seat_platens(
        specimen.world, top=top, bottom=bottom, area=wd, stress=cfg.loading.seating_stress, vmax=v
    )
    # The middle half of the height: away from the platens' end effects.
    gauge = LateralGauge(specimen.world, 0.25 * h, 0.75 * h)
    bar, update = progress_callback("UCS axial strain", cfg.stop.max_strain, progress)
    with bar:
        return drive_platens(
            specimen.world,
            top=top,
            bottom=bottom,
            velocity=v,
            length0=h,
            stress_per_force=1.0 / wd,
            stop=cfg.stop.rule(),
            sample_every=cfg.loading.sample_every,
            max_steps=cfg.loading.max_steps,
            lateral=gauge,
            progress=update,
        )


def summarize(cfg: UCSConfig, specimen: Specimen, run: PlatenRun) -> dict:
    eps, sig = run.array("axial_strain"), run.array("axial_stress_pa")
    _, eps_peak, ucs = peak(eps, sig)
    # The secant runs from the seated start (stress sig[0] ~ the seating stress, strain 0).
    e50, eps50, _ = secant_at_fraction(eps, sig - sig[0], 0.5)
    nu = poisson_at_strain(eps, run.array("lateral_strain"), eps50)
    return {
        "ucs_pa": ucs,
        "axial_strain_at_peak": eps_peak,
        "young_modulus_pa": e50,
        "poisson_ratio": nu,
        **crack_summary(specimen.world),
        **specimen_summary(specimen),
        "strain_rate_per_s": cfg.loading.strain_rate,
        "inertial_number": quasi_static_check(cfg.loading.strain_rate, specimen, ucs),
        **run_stats(run),
    }


run_ucs = make_runner(
    test="ucs",
    title="UCS test",
    load=compress,
    summarize=summarize,
    stress_label="axial stress",
)
