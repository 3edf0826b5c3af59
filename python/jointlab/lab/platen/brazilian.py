"""Brazilian (indirect tensile) test: a bonded disc squeezed between two flat
frictionless platens; the tensile strength is sigma_t = 2 F / (pi D t) at the peak force
(ISRM 1978 suggested method; t = 1 m for 2D discs)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydantic import Field, model_validator

from jointlab.engine import World
from jointlab.lab.cracks import crack_summary
from jointlab.lab.platen.analysis import PostPeakStop, peak
from jointlab.lab.platen.common import (
    LoadingConfig,
    StopConfig,
    make_runner,
    progress_callback,
    quasi_static_check,
    run_stats,
    specimen_summary,
)
from jointlab.lab.platen.platens import PlatenRun, drive_platens, seat_platens
from jointlab.lab.specimen_test import SpecimenTest
from jointlab.specimen import Specimen


class BrazilianStop(StopConfig):
    # The platens' closure over the diameter stands in for the axial strain here.
    max_strain: float = Field(default=0.05, gt=0)
    # A stress drop ends the test only once a crack lies in the middle of the loaded diameter,
    # |y - y_centre| <= split_zone x the disc's radius: a valid Brazilian failure is a split
    # that starts near the centre (ISRM 1978), while the discs under a flat platen can crush
    # first (cracks within ~0.15 R of the platen), the force falling and rising again.
    # require_split = false: any drop ends it (the rule before).
    require_split: bool = True
    split_zone: float = Field(default=0.5, gt=0, le=1)


class BrazilianConfig(SpecimenTest):
    loading: LoadingConfig = Field(default_factory=LoadingConfig)
    stop: BrazilianStop = Field(default_factory=BrazilianStop)

    @model_validator(mode="after")
    def _disc(self) -> BrazilianConfig:
        if self.specimen.shape != "disc":
            raise ValueError("specimen.shape must be 'disc' for the Brazilian test")
        return self


def place_platens(specimen: Specimen) -> tuple[int, int]:
    """Replace the genesis ring by two horizontal platens touching the disc's top and bottom
    particles; return (top, bottom)."""
    w = specimen.world
    w.remove_walls(list(specimen.walls["ring"]))
    pos, r = w.positions, w.radii
    d = specimen.diameter
    cx = d / 2
    y_top = float((pos[:, 1] + r).max())
    y_bot = float((pos[:, 1] - r).min())
    top = w.add_wall((cx - 0.6 * d, y_top), (cx + 0.6 * d, y_top), "platen")
    bottom = w.add_wall((cx - 0.6 * d, y_bot), (cx + 0.6 * d, y_bot), "platen")
    return top, bottom


@dataclass
class SplitStop:
    """``rule``'s stop, except that a stress drop counts only once the world has a crack within
    ``half_band`` of ``y_centre`` (a split through the middle, not a crush under a platen)."""

    rule: PostPeakStop
    world: World
    y_centre: float
    half_band: float

    def reason(self, strain: float, stress: float, peak_stress: float) -> str | None:
        why = self.rule.reason(strain, stress, peak_stress)
        if why is None or strain >= self.rule.max_strain:
            return why
        y = self.world.cracks()["y"]
        return why if np.any(np.abs(y - self.y_centre) <= self.half_band) else None


def squeeze(cfg: BrazilianConfig, specimen: Specimen, progress: bool | None = None) -> PlatenRun:
    top, bottom = place_platens(specimen)
    d = specimen.diameter
    v = 0.5 * cfg.loading.strain_rate * d
    # Seat on a line load: the seating "stress" is a force per platen length, so give it over
    # the diameter; it is tiny beside the peak either way.
    seat_platens(
        specimen.world, top=top, bottom=bottom, area=d, stress=cfg.loading.seating_stress, vmax=v
    )
    stop = cfg.stop.rule()
    if cfg.stop.require_split:
        # The disc is centred at (D / 2, D / 2) (PackingConfig).
        stop = SplitStop(stop, specimen.world, d / 2, cfg.stop.split_zone * d / 2)
    bar, update = progress_callback("Brazilian closure / D", cfg.stop.max_strain, progress)
    with bar:
        return drive_platens(
            specimen.world,
            top=top,
            bottom=bottom,
            velocity=v,
            length0=d,
            stress_per_force=2.0 / (math.pi * d),  # sigma_t = 2 F / (pi D t), t = 1 m
            stop=stop,
            sample_every=cfg.loading.sample_every,
            max_steps=cfg.loading.max_steps,
            progress=update,
        )


def summarize(cfg: BrazilianConfig, specimen: Specimen, run: PlatenRun) -> dict:
    _, closure_at_peak, sigma_t = peak(run.array("axial_strain"), run.array("axial_stress_pa"))
    force = float(run.array("platen_force_n_per_m").max())
    return {
        "tensile_strength_pa": sigma_t,
        "peak_force_n_per_m": force,
        "closure_over_diameter_at_peak": closure_at_peak,
        "diameter_m": specimen.diameter,
        **crack_summary(specimen.world),
        **specimen_summary(specimen),
        "inertial_number": quasi_static_check(cfg.loading.strain_rate, specimen, sigma_t),
        **run_stats(run),
    }


run_brazilian = make_runner(
    test="brazilian",
    title="Brazilian test",
    load=squeeze,
    summarize=summarize,
    stress_label="sigma_t = 2F / (pi D)",
    strain_label="platen closure / D",
)
