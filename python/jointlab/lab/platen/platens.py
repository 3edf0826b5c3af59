"""The loading loop shared by the platen tests (UCS, biaxial, Brazilian): two walls driven
towards each other at a constant velocity, sampled every so many steps, stopped by a rule.

Only the sampling runs in Python: between samples the engine cycles on its own with the GIL
released, so Python's share of the run time is a few array reads per sample.

Signs: compression positive. The axial force is the mean of what the specimen pushes on the
two platens; the axial displacement is how far they have closed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from jointlab.engine import World
from jointlab.errors import JointlabError
from jointlab.lab.platen.analysis import StopRule


@dataclass
class PlatenRun:
    """What the loop records: one entry per sample, SI units."""

    columns: dict[str, list[float]] = field(default_factory=dict)
    stop_reason: str = ""
    steps: int = 0
    wall_seconds: float = 0.0
    engine_seconds: float = 0.0

    def add(self, row: dict[str, float]) -> None:
        for k, v in row.items():
            self.columns.setdefault(k, []).append(float(v))

    def array(self, name: str) -> np.ndarray:
        return np.asarray(self.columns[name])


class LateralGauge:
    """Lateral strain of the middle of a specimen from the displacement of every particle in
    a band: the least-squares slope of u_x against x over the particles whose centres start in
    [y_lo, y_hi], compression positive (eps_lat = -du_x/dx). A fit over hundreds of particles is
    immune to one edge particle spalling off, which a width taken from the outermost particles
    is not; it is the 2D analogue of the strain-rate measurement regions of Potyondy & Cundall
    (2004)."""

    def __init__(self, world: World, y_lo: float, y_hi: float):
        pos = world.positions
        self.band = np.nonzero((pos[:, 1] >= y_lo) & (pos[:, 1] <= y_hi))[0]
        if self.band.size < 10:
            raise JointlabError("too few particles in the gauge band to measure lateral strain")
        self.x0 = pos[self.band, 0]
        self.xc = self.x0 - self.x0.mean()
        self.sxx = float(self.xc @ self.xc)

    def __call__(self, world: World) -> float:
        ux = world.positions[self.band, 0] - self.x0
        return -float(self.xc @ (ux - ux.mean())) / self.sxx


def seat_platens(
    world: World,
    *,
    top: int,
    bottom: int,
    area: float,
    stress: float,
    vmax: float,
    block: int = 500,
    max_steps: int = 200_000,
    tolerance: float = 0.05,
) -> int:
    """Let the platens settle to a small seating stress before loading, as a lab machine does.

    After genesis the specimen still carries its locked-in stress against the platens; loading
    from there would put an initial stress on the curve and bias the secant modulus. The top
    platen is servo-controlled to `stress` (Pa) with the bottom one fixed until the stress is
    within `tolerance` of it; then the servo is switched off. Returns the steps taken.
    """
    servo = world.add_servo([top], (0.0, -1.0), stress, area=area, vmax=vmax)
    world.set_wall_velocity(bottom, (0.0, 0.0))
    steps = 0
    while steps < max_steps:
        world.cycle(block)
        steps += block
        s = world.servo(servo)
        if abs(s["measured_stress"] - stress) <= tolerance * stress:
            break
    world.set_servo_enabled(servo, False)
    world.set_wall_velocity(top, (0.0, 0.0))
    return steps


def drive_platens(
    world: World,
    *,
    top: int,
    bottom: int,
    velocity: float,
    length0: float,
    stress_per_force: float,
    stop: StopRule,
    sample_every: int,
    max_steps: int,
    lateral: Callable[[World], float] | None = None,
    progress: Callable[[dict[str, float]], None] | None = None,
    extra: Callable[[World], dict[str, float]] | None = None,
) -> PlatenRun:
    """Close the platens `top` (moving down) and `bottom` (moving up), each at `velocity`
    (m/s), until `stop` says so or `max_steps` pass. A negative `velocity` opens them (the
    unloading branch of a closure test); the columns keep their signs.

    `length0` is the initial specimen length between the platens (for the axial strain),
    `stress_per_force` turns the mean platen force (N/m) into the reported stress (1 / width for
    UCS and biaxial, 2 / (pi D) for the Brazilian test). `lateral` returns the current lateral
    strain (compression positive), or None to skip it. `extra` returns more named columns to
    record with each sample.
    """
    if velocity == 0 or not np.isfinite(velocity):
        raise JointlabError(f"platen velocity must be finite and nonzero, got {velocity}")
    if sample_every < 1:
        raise JointlabError(f"sample_every must be >= 1, got {sample_every}")
    world.set_wall_velocity(top, (0.0, -velocity))
    world.set_wall_velocity(bottom, (0.0, velocity))
    d0 = world.wall_displacements
    run = PlatenRun()
    peak = 0.0
    t_start = time.perf_counter()
    while run.steps < max_steps:
        t0 = time.perf_counter()
        world.cycle(sample_every)
        run.engine_seconds += time.perf_counter() - t0
        run.steps += sample_every
        f = world.wall_forces
        d = world.wall_displacements - d0
        # The specimen pushes the top platen up (+y) and the bottom one down (-y).
        force = 0.5 * (f[top, 1] - f[bottom, 1])
        closure = d[bottom, 1] - d[top, 1]
        strain = closure / length0
        stress = force * stress_per_force
        tension, shear = world.crack_counts()
        row = {
            "step": world.step,
            "time_s": world.time,
            "axial_strain": strain,
            "axial_stress_pa": stress,
            "platen_force_n_per_m": force,
            "cracks_tension": tension,
            "cracks_shear": shear,
        }
        if lateral is not None:
            row["lateral_strain"] = lateral(world)
        if extra is not None:
            row.update(extra(world))
        run.add(row)
        peak = max(peak, stress)
        if progress is not None:
            progress({"strain": strain, "stress": stress, "peak": peak, "steps": run.steps})
        reason = stop.reason(strain, stress, peak)
        if reason:
            run.stop_reason = reason
            break
    else:
        run.stop_reason = f"step limit {max_steps} reached"
    world.set_wall_velocity(top, (0.0, 0.0))
    world.set_wall_velocity(bottom, (0.0, 0.0))
    run.wall_seconds = time.perf_counter() - t_start
    return run
