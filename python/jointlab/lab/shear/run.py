"""The direct shear test: CNL or CNS shear of a jointed specimen in a shear box.

Stages: build the jointed specimen (specimen/jointed.py), put it in the box (lab/shear/box.py),
consolidate (the top servo brings the normal stress to sigma_n0 and the specimen to
equilibrium), then shear the moving half at a constant velocity to the target displacement,
sampling every ``sample_every`` steps. The engine does every time step; Python reads a few
numbers per sample. The run checkpoints every ``checkpoint_seconds`` and
:func:`resume_shear` continues a killed run to the same history.

Signs: compression positive; the normal displacement is dilation positive; the shear stress is
positive in the direction the moving half drives the joint.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from pathlib import Path

import numpy as np

from jointlab.config import load_config
from jointlab.engine import World
from jointlab.errors import JointlabError
from jointlab.lab.cracks import crack_summary
from jointlab.lab.shear.box import ShearBox, build_shear_box
from jointlab.lab.shear.config import ShearConfig
from jointlab.lab.shear.measure import ShearGauge, circle_centres
from jointlab.lab.shear.results import finish
from jointlab.results.checkpoint import Checkpointer, DamagedCheckpoint, checkpoint_files, checksum
from jointlab.results.files import atomic_write
from jointlab.results.progress import Progress, StageLog
from jointlab.results.store import CHECKPOINT_DIR, RunFolder
from jointlab.specimen.jointed import LAW_NAMES, build_jointed_specimen
from jointlab.theory.inertial import QUASI_STATIC_LIMIT

# Consolidation cycles in blocks of this many steps between looks at the servo.
CONSOLIDATION_BLOCK = 500
# The servo moves the platen at most this many mean diameters per second (or twice the shear
# velocity, if faster, so it can follow the steepest dilation): fast enough to find the
# specimen in consolidation, slow enough not to hit it.
SERVO_VMAX_FACTOR = 50.0


def consolidate(world: World, box: ShearBox, cfg: ShearConfig) -> int:
    """Cycle until the normal stress is within tolerance of its target and the specimen is in
    equilibrium; returns the steps taken. Raises JointlabError if it never gets there."""
    n = cfg.normal
    steps = 0
    while steps < n.max_consolidation_steps:
        world.cycle(CONSOLIDATION_BLOCK)
        steps += CONSOLIDATION_BLOCK
        s = box.normal(world)
        err = abs(s["normal_stress_pa"] - n.stress) / n.stress
        if err <= n.consolidation_tolerance and world.equilibrium_ratio() <= n.consolidation_ratio:
            return steps
    raise JointlabError(
        f"normal.max_consolidation_steps: the normal stress did not settle within "
        f"{n.consolidation_tolerance:.0%} of {n.stress / 1e6:.4g} MPa in {steps} steps "
        f"(last {box.normal(world)['normal_stress_pa'] / 1e6:.4g} MPa); raise "
        "max_consolidation_steps or check the joint's stiffness"
    )


class ShearLoop:
    """The shearing stage: state that a checkpoint must carry lives in ``state``."""

    def __init__(
        self, world: World, box: ShearBox, gauge: ShearGauge, cfg: ShearConfig, state, root: Path
    ):
        self.w, self.box, self.gauge, self.cfg, self.state = world, box, gauge, cfg, state
        self.root = Path(root)
        self.peak_bytes: bytes | None = None
        self._t0 = time.perf_counter()
        self._wall0 = state["wall_seconds"]

    def clock(self) -> None:
        """Book the wall time so far into the state (the run's total across resumes)."""
        self.state["wall_seconds"] = self._wall0 + time.perf_counter() - self._t0

    def row(self) -> dict[str, float]:
        w, box = self.w, self.box
        row = {
            "step": w.step,
            "time_s": w.time,
            "shear_displacement_m": box.shear_displacement(w),
            "shear_stress_pa": box.reaction(w) / self.gauge.length,
        }
        row |= box.normal(w)
        if len(box.tops) > 1:
            row["tilt_rad"] = box.tilt(w)
        row |= self.gauge.sample(w)
        cracks = crack_summary(w)
        row |= {
            "particles_lost": box.lost_particles(w),
            "cracks_tension": cracks["cracks_tension"],
            "cracks_shear": cracks["cracks_shear"],
            "broken_bond_fraction": cracks["broken_bond_fraction"],
            "kinetic_energy_j_per_m": w.energy()["kinetic"],
        }
        return row

    def run(self, hist, snaps, ckpt: Checkpointer, bar: Progress) -> None:
        st, sh = self.state, self.cfg.shearing
        # Time in this loop, booked into the state before each checkpoint so that it adds up
        # across resumes; the engine's share of it is the run's engine_fraction.
        t_loop = time.perf_counter()
        target = float(sh.displacement)
        pending = sorted(float(d) for d in sh.snapshots_at if d < target)
        pending = pending[st["snapshots_done"] :]
        while True:
            u = st["last_displacement_m"]
            if u >= target or st["steps"] >= sh.max_steps:
                st["stop_reason"] = (
                    "shear displacement reached"
                    if u >= target
                    else f"step limit shearing.max_steps = {sh.max_steps} reached"
                )
                st["shear_seconds"] += time.perf_counter() - t_loop
                break
            t0 = time.perf_counter()
            self.w.cycle(sh.sample_every)
            st["engine_seconds"] += time.perf_counter() - t0
            st["steps"] += sh.sample_every
            row = self.row()
            hist.append(row)
            u, tau = row["shear_displacement_m"], row["shear_stress_pa"]
            st["last_displacement_m"] = u
            if row["particles_lost"] > st.get("particles_lost", 0):
                st["particles_lost"] = row["particles_lost"]
                warnings.warn(
                    f"{row['particles_lost']} disc(s) outside the shear box at "
                    f"{u * 1e3:.3g} mm of shear (summary.json: particles_lost)",
                    stacklevel=2,
                )
            if math.isnan(st["peak_pa"]) or tau > st["peak_pa"]:  # NaN: no peak yet
                st["peak_pa"], st["peak_displacement_m"] = tau, u
                # Keep the world at the peak (a few ms to serialise); its snapshot and force
                # chains are written from it at the next checkpoint and at the end.
                self.peak_bytes = self.w.to_bytes()
            while pending and u >= pending[0]:
                snaps.write(self.w, u, f"u{pending.pop(0) * 1e3:g}mm")
                st["snapshots_done"] += 1
            bar.update(u, tau, steps=int(st["steps"]))
            if ckpt.due():
                now = time.perf_counter()
                st["shear_seconds"] += now - t_loop
                t_loop = now
                self.save(ckpt, snaps)

    def save(self, ckpt: Checkpointer, snaps) -> None:
        """Checkpoint. A new peak world is written first (its snapshot and peak.ckpt), so a
        resumed run has it even if the peak came before the kill; a kill between the two
        leaves a peak newer than the state, which the resumed run reaches again identically."""
        if self.peak_bytes is not None:
            self.write_peak(snaps)
        self.clock()
        ckpt.save(self.w, self.state)

    def write_peak(self, snaps) -> None:
        snaps.write(self.peak_world(), self.state["peak_displacement_m"], "peak", replace=True)
        atomic_write(peak_file(self.root), self.peak_bytes)
        # Checked when the file is read back, as the checkpoint's own world is.
        self.state["peak_checksum"] = checksum(self.peak_bytes)
        self.peak_bytes = None

    def peak_world(self) -> World | None:
        """The world at the peak shear stress (None before any sample)."""
        if self.peak_bytes is not None:
            return World.from_bytes(self.peak_bytes)
        path = peak_file(self.root)
        if not path.exists():
            return None
        data = path.read_bytes()
        if checksum(data) != self.state.get("peak_checksum"):
            raise DamagedCheckpoint(
                f"{path} is damaged (its checksum does not match the one recorded when it was"
                " written); start the run again with --overwrite"
            )
        return World.from_bytes(data)


def _setup(cfg: ShearConfig, base_dir: Path | None, progress) -> tuple:
    """Build the specimen, the box and the gauge; consolidate. Returns (world, box, gauge,
    state)."""
    log = StageLog("set-up", enabled=progress)
    js = build_jointed_specimen(
        cfg.specimen, cfg.material, cfg.joint, threads=cfg.threads, base_dir=base_dir, progress=log
    )
    w = js.world
    d_mean = js.specimen.r_min + js.specimen.r_max
    box = build_shear_box(
        js,
        moving=cfg.box.moving,
        normal_stress=cfg.normal.stress,
        k_cns=cfg.normal.k_cns,
        upper_rotation=cfg.box.upper_rotation,
        servo_gain=cfg.normal.servo_gain,
        servo_vmax=max(SERVO_VMAX_FACTOR * d_mean, 2 * cfg.velocity()),
        gap=2 * js.specimen.r_max if cfg.box.gap is None else cfg.box.gap,
        servo_integral_gain=cfg.normal.servo_integral_gain,
    )
    radius = cfg.circle_radius()
    centres = circle_centres(js, cfg.shearing.circles, radius)
    sign = 1.0 if cfg.box.moving == "lower" else -1.0
    gauge = ShearGauge(js.joint, js.length, centres, radius, sign)
    log("consolidation under the normal stress", force=True)
    steps = consolidate(w, box, cfg)
    if js.normalize_sections() != 1.0:
        # The joint's forces changed by the factor: consolidate again on its own sections.
        steps += consolidate(w, box, cfg)
    box.start_shearing(w, cfg.velocity())
    state = {
        "box": dataclasses.asdict(box),
        "joint": js.joint,
        "joint_length_m": js.length,
        "polyline": js.polyline.tolist(),
        "centres": centres.tolist(),
        "radius": radius,
        "sign": sign,
        "specimen": js.summary(),
        "consolidation_steps": steps,
        "joint_section_scale": js.section_scale,
        "last_displacement_m": 0.0,
        "steps": 0,
        "snapshots_done": 0,
        "peak_pa": float("nan"),
        "peak_displacement_m": float("nan"),
        "peak_checksum": None,
        "stop_reason": "",
        "wall_seconds": 0.0,
        "engine_seconds": 0.0,
        "shear_seconds": 0.0,
    }
    return w, box, gauge, state


def _restore(state: dict) -> tuple[ShearBox, ShearGauge]:
    box = ShearBox(**state["box"])
    centres = np.asarray(state["centres"], dtype=float).reshape(-1, 2)
    gauge = ShearGauge(
        state["joint"], state["joint_length_m"], centres, state["radius"], state["sign"]
    )
    return box, gauge


def peak_file(root: Path) -> Path:
    """Where the world at the peak waits between checkpoints and the end of the run."""
    return Path(root) / CHECKPOINT_DIR / "peak.ckpt"


def run_shear(
    cfg: ShearConfig,
    out,
    *,
    overwrite: bool = False,
    progress: bool | None = None,
    base_dir: Path | None = None,
    resume: bool = False,
) -> dict:
    """Run the direct shear test into the run folder ``out``; return the summary."""
    run = RunFolder(out, overwrite=overwrite, resume=resume)
    run.begin(cfg, seed=cfg.specimen.seed, threads=cfg.threads, test="shear")
    i = cfg.inertial_number()
    if i > QUASI_STATIC_LIMIT:
        warnings.warn(
            f"inertial number {i:.2e} is above {QUASI_STATIC_LIMIT:g}: the shear is not "
            "quasi-static; lower shearing.velocity or shearing.inertial_number",
            stacklevel=2,
        )
    ckpt = Checkpointer(run, every_seconds=cfg.shearing.checkpoint_seconds)
    loaded = ckpt.load()
    if loaded is None:
        t0 = time.perf_counter()
        w, box, gauge, state = _setup(cfg, base_dir, progress)
        state["wall_seconds"] = time.perf_counter() - t0
        ckpt.save(w, state)  # consolidated: a resume never redoes the genesis
    else:
        w, state = loaded
        w.threads = cfg.threads
        box, gauge = _restore(state)
    hist = run.history()
    snaps = run.snapshots(law_names=LAW_NAMES)
    loop = ShearLoop(w, box, gauge, cfg, state, run.root)
    bar = Progress(
        f"shear {cfg.normal.stress / 1e6:g} MPa",
        float(cfg.shearing.displacement),
        unit="mm",
        start=0.0,
        watch="shear stress",
        watch_unit="MPa",
        enabled=progress,
    )
    with bar:
        loop.run(hist, snaps, ckpt, bar)
    hist.close()
    summary = finish(run, cfg, w, box, loop, snaps)
    ckpt.clear()
    return summary


def resume_shear(folder, *, progress: bool | None = None) -> dict:
    """Continue a killed shear run from its last checkpoint; the history it ends with is the
    one an uninterrupted run writes."""
    run_dir = Path(folder)
    if not (run_dir / "config.toml").exists():
        raise JointlabError(f"nothing to resume in {run_dir}: it holds no config.toml")
    if not checkpoint_files(run_dir):
        if (run_dir / "summary.json").exists():
            raise JointlabError(f"{run_dir} holds a finished run (summary.json): nothing to resume")
        raise JointlabError(
            f"{run_dir} has no checkpoint: the run stopped before its specimen was consolidated;"
            " start it again with jointlab shear ... --overwrite"
        )
    cfg = load_config(run_dir / "config.toml", ShearConfig)
    return run_shear(cfg, run_dir, progress=progress, resume=True, base_dir=run_dir)
