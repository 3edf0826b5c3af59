"""Direct tension test: the particles of a band at each end of a rectangular
specimen are gripped (their motion prescribed) and pulled apart at a constant strain rate;
the tensile stress is the grips' reaction over the specimen width. Tension positive here."""

from __future__ import annotations

import time

import numpy as np
from pydantic import Field

from jointlab.config import StrictModel
from jointlab.engine import World
from jointlab.lab.cracks import crack_summary
from jointlab.lab.platen.analysis import PostPeakStop, peak
from jointlab.lab.platen.common import (
    LoadingConfig,
    make_runner,
    progress_callback,
    quasi_static_check,
    run_stats,
    specimen_summary,
)
from jointlab.lab.platen.platens import PlatenRun
from jointlab.lab.specimen_test import SpecimenTest
from jointlab.specimen import Specimen


class TensionStop(StrictModel):
    """A tension specimen fails abruptly: stop once the stress has fallen to drop_fraction of
    the peak, or at max_strain."""

    drop_fraction: float = Field(default=0.3, gt=0, lt=1)
    max_strain: float = Field(default=0.01, gt=0)
    min_strain: float = Field(default=1e-5, ge=0)

    def rule(self) -> PostPeakStop:
        return PostPeakStop(self.drop_fraction, self.max_strain, self.min_strain)


class TensionConfig(SpecimenTest):
    loading: LoadingConfig = Field(default_factory=LoadingConfig)
    stop: TensionStop = Field(default_factory=TensionStop)
    # Grip bands: this many largest-particle diameters at each end.
    grip_diameters: float = Field(default=2.0, gt=0)


def grip(specimen: Specimen, diameters: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Remove the walls, fix the particles in the end bands; return (top, bottom, gauge)."""
    w = specimen.world
    w.remove_walls(sorted(specimen.walls.values()))
    y = w.positions[:, 1]
    band = diameters * 2 * specimen.r_max
    top = np.nonzero(y >= specimen.height - band)[0]
    bottom = np.nonzero(y <= band)[0]
    w.fix(top.tolist())
    w.fix(bottom.tolist())
    gauge = specimen.height - 2 * band
    return top, bottom, gauge


def pull(cfg: TensionConfig, specimen: Specimen, progress: bool | None = None) -> PlatenRun:
    w: World = specimen.world
    top, bottom, gauge = grip(specimen, cfg.grip_diameters)
    v = 0.5 * cfg.loading.strain_rate * gauge
    vel = np.zeros((len(w), 2))
    vel[top, 1] = v
    vel[bottom, 1] = -v
    w.set_velocities(vel)
    w.set_angular_velocities(np.zeros(len(w)))
    y_top0, y_bot0 = w.positions[top, 1].mean(), w.positions[bottom, 1].mean()
    stop = cfg.stop.rule()
    run = PlatenRun()
    peak_s = 0.0
    bar, update = progress_callback("tension strain", cfg.stop.max_strain, progress)
    t_start = time.perf_counter()
    with bar:
        while run.steps < cfg.loading.max_steps:
            t0 = time.perf_counter()
            w.cycle(cfg.loading.sample_every)
            run.engine_seconds += time.perf_counter() - t0
            run.steps += cfg.loading.sample_every
            pos, f = w.positions, w.forces
            stretch = (pos[top, 1].mean() - y_top0) - (pos[bottom, 1].mean() - y_bot0)
            strain = stretch / gauge
            # The specimen pulls the top grip down and the bottom grip up; average the two.
            force = 0.5 * (-f[top, 1].sum() + f[bottom, 1].sum())
            stress = force / specimen.width
            tension, shear = w.crack_counts()
            run.add(
                {
                    "step": w.step,
                    "time_s": w.time,
                    "axial_strain": strain,
                    "axial_stress_pa": stress,
                    "platen_force_n_per_m": force,
                    "cracks_tension": tension,
                    "cracks_shear": shear,
                }
            )
            peak_s = max(peak_s, stress)
            update({"strain": strain, "stress": stress, "peak": peak_s, "steps": run.steps})
            reason = stop.reason(strain, stress, peak_s)
            if reason:
                run.stop_reason = reason
                break
        else:
            run.stop_reason = f"step limit {cfg.loading.max_steps} reached"
    run.wall_seconds = time.perf_counter() - t_start
    return run


def summarize(cfg: TensionConfig, specimen: Specimen, run: PlatenRun) -> dict:
    _, strain_at_peak, sigma_t = peak(run.array("axial_strain"), run.array("axial_stress_pa"))
    return {
        "tensile_strength_pa": sigma_t,
        "strain_at_peak": strain_at_peak,
        **crack_summary(specimen.world),
        **specimen_summary(specimen),
        "inertial_number": quasi_static_check(cfg.loading.strain_rate, specimen, max(sigma_t, 1.0)),
        **run_stats(run),
    }


run_tension = make_runner(
    test="tension",
    title="Direct tension test",
    load=pull,
    summarize=summarize,
    stress_label="tensile stress",
    strain_label="axial strain (tension)",
)
