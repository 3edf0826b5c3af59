"""Steering a genesis world between settles: cycling to equilibrium, the mean stress of the
container (or of each block of shear box genesis) and the installation of the locked-in stress
by scaling radii. The genesis world and the test world each have one (docs/specimen.md)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

import jointlab.specimen.packing as pk
import jointlab.specimen.stress as st
from jointlab.engine import World
from jointlab.specimen.config import PackingConfig

# Steps between two looks at the equilibrium ratio (inside the engine, World.cycle_until): a
# settle takes 500-20000 steps, so stopping within 250 of equilibrium costs little.
BLOCK = 250
# Radius changes per stress-installation step stay below 0.2%: a loose packing then jams
# gently instead of being squeezed (0.2% of radius is ~0.003 of porosity).
MAX_SCALE_STEP = 0.002
# Learned stress steps (``stress_steering = "learned"``): aim at this fraction of the gap,
# dividing the affine step by the last measured response, by at most STEER_MAX_GAIN.
STEER_CLOSE = 0.85
STEER_MAX_GAIN = 1.25

Progress = Callable[[str, dict], None]


class Steer:
    """Cycling helpers shared by the genesis world and the test world."""

    def __init__(
        self,
        world: World,
        area: float,
        cfg: PackingConfig,
        report: Progress,
        blocks: np.ndarray | None = None,
        block_areas: np.ndarray | None = None,
    ):
        self.w, self.area, self.cfg, self.report = world, area, cfg, report
        # While a divider separates the blocks (shear box genesis) each is a container of its
        # own: its stress is installed by its own radius scale (both blocks fill their area
        # with the same solid fraction, but the thinner one, or the one with larger discs
        # relative to its size, has more wall-loosened packing and jams at a higher porosity:
        # one scale for both would jam one and leave the other loose), and its floaters grow
        # towards its own discs only.
        self.blocks, self.block_areas = blocks, block_areas
        # Walls whose contacts do not count for floaters: the divider's (temporary).
        self.temporary: list[int] = []
        # Largest radius a floater may grow to (None: no limit), per disc.
        self.r_cap: np.ndarray | None = None
        # Floaters grow towards both blocks' discs (packing.floater_radii's ``across``).
        self.across = False
        self.steps = 0
        # Floater seating ("seat", or the fallback of "grow_then_seat"): the container's walls
        # as lines, and the overlap of a seated floater's contacts as a fraction of its radius.
        self.walls: tuple[np.ndarray, np.ndarray] | None = None
        self.seat_strain = pk.FLOATER_OVERLAP

    def settle(self, tol: float, max_steps: int, min_steps: int = 2 * BLOCK) -> float:
        """Cycle in blocks until the equilibrium ratio is below ``tol`` (or max_steps).

        The engine looks at the ratio every BLOCK steps itself (``World.cycle_until``, the
        same ratio as :func:`stress.unbalanced_ratio`), so a settle is one call however long
        it takes; max_steps is rounded up to whole blocks, as the looks fall on them."""
        limit = -(-max(max_steps, 1) // BLOCK) * BLOCK
        done, q = self.w.cycle_until(limit, tol, check=BLOCK, min_steps=min_steps)
        self.steps += done
        return q

    def stresses(self) -> np.ndarray:
        """Mean stress of the container, or of each block."""
        if self.blocks is None:
            return np.array([st.mean_stress(self.w, self.area)])
        return st.block_mean_stress(self.w, self.block_areas, self.blocks)

    def slopes(self, emod: float | np.ndarray) -> np.ndarray:
        if self.blocks is None:
            return np.array([st.contact_stiffness_sum(self.w, self.area, emod)])
        return st.block_stiffness_sum(self.w, self.block_areas, self.blocks, emod)

    def scale_radii(self, factor: float | np.ndarray) -> None:
        self.w.set_radii(self.w.radii * factor)
        self.w.set_velocities(np.zeros((len(self.w), 2)))

    def porosity(self) -> float:
        r = self.w.radii
        return 1.0 - float(np.sum(np.pi * r * r)) / self.area

    def block_porosity(self) -> np.ndarray:
        r = self.w.radii
        solid = np.bincount(self.blocks, np.pi * r * r, minlength=len(self.block_areas))
        return 1.0 - solid / self.block_areas

    def install_stress(
        self, target: float, tol: float, emod: float | np.ndarray, max_steps: int
    ) -> None:
        """Scale every radius by one factor (one per block) until the mean stress (of each
        block) is within tol of target.

        Each step is e = (target - sigma) / S with S the stiffness of the current contacts if
        no disc moved (:func:`stress.contact_stiffness_sum`). Rearrangement makes the real
        response softer than S, so the steps undershoot and the stress approaches the target
        from one side: it never overshoots into unjamming, which would let the packing
        collapse and lose its porosity (a secant iteration did exactly that).

        ``stress_steering = "learned"``: each step after the first is divided by the response
        the last one met (measured change / S e, ~0.7 in a frictionless packing near jamming:
        the non-affine relaxation), aiming at STEER_CLOSE of the gap, by at most
        STEER_MAX_GAIN: the real response would have to be 1 / STEER_CLOSE times stiffer than
        the last one's before a step overshoots, and a block whose step overshoots goes back to
        the affine steps.
        """
        learned = self.cfg.stress_steering == "learned"
        sig = self.stresses()
        gain = np.ones(len(sig))
        frozen = np.zeros(len(sig), dtype=bool)
        for _ in range(60):
            done = np.abs(sig - target) <= tol * target
            if np.all(done):
                break
            slope = self.slopes(emod)
            e = np.full(len(sig), MAX_SCALE_STEP)
            stiff = slope > 0
            e[stiff] = gain[stiff] * (target - sig[stiff]) / slope[stiff]
            e = np.where(done, 0.0, np.clip(e, -MAX_SCALE_STEP, MAX_SCALE_STEP))
            self.scale_radii(1.0 + (float(e[0]) if self.blocks is None else e[self.blocks]))
            self.settle(self.cfg.equilibrium_ratio, max_steps)
            old, sig = sig, self.stresses()
            if learned:
                # Overshot (crossed the target by more than tol): affine steps from here on.
                frozen |= (np.sign(target - sig) != np.sign(target - old)) & ~(
                    np.abs(sig - target) <= tol * target
                )
                pred = slope * e
                k = np.ones(len(sig))
                k[pred != 0] = (sig - old)[pred != 0] / pred[pred != 0]
                learnt = np.clip(STEER_CLOSE / np.clip(k, 1e-3, 1.0), 1.0, STEER_MAX_GAIN)
                gain = np.where(frozen, 1.0, np.where(pred != 0, learnt, gain))
            info = dict(stress_pa=self.mean(sig), target_pa=target, porosity=self.porosity())
            if self.blocks is not None:
                info["block_stress_pa"] = sig.tolist()
                info["block_porosity"] = self.block_porosity().tolist()
            self.report("stress", info | dict(steps=self.steps))

    def mean(self, sig: np.ndarray) -> float:
        """The container's mean stress from the blocks' (Love's sums add up)."""
        if self.blocks is None:
            return float(sig[0])
        return float(np.sum(sig * self.block_areas) / self.area)
