"""Closure of a joint measured from the particles on its two sides, not from the walls.

A wall-to-wall displacement holds the rock's compression as well as the joint's; the improved shear
box genesis study mounted its transducers on the blocks as close to the joint as possible and
measured the DEM joint "by the overlap between particles lying on both sides". :class:`JointGauge`
does the discrete analogue: in a band of discs on each side of the profile it fits the vertical
displacement against height above the profile, u_y = a + e h (least squares), and evaluates the
line at the mean height of that side's surface discs (those whose centres lie within their
radius of the profile). The closure is u_lower - u_upper there (closing positive).

Why there and not at the profile: the fitted slope e is the block's own strain, so the rock's
compression between the band and the joint is removed by the fit, not neglected; but between a
surface disc's centre and the profile there is no rock to compress, only the rigid half-disc
whose contact across the joint is the joint. A smooth joint's closure is the approach of the two
centres, so the gauge reads the blocks at the centres. (At the profile it would read less by the
strain over one diameter: 1.5% at 10 MPa for two aligned rows of 1 mm discs of a 2 GPa rock.)
A band of three mean diameters holds several rows, enough for a steady slope, and stays clear of
the platens.

:func:`joint_contact_closures` gives the engine's own view: the closure of every contact across
the joint, read back from its normal force through the set law (the contacts expose forces,
not their closure state).
"""

from __future__ import annotations

import numpy as np

from jointlab.errors import JointlabError
from jointlab.lab.closure.theory import law_closure
from jointlab.specimen.joint_config import SmoothJointConfig

# Fewest discs a band may hold: a line fit through fewer is noise.
MIN_BAND = 8
# A disc whose centre lies within this many of its radii of the profile is a surface disc.
SURFACE_MARGIN = 1.05


def height_above(polyline, positions) -> np.ndarray:
    """Vertical distance of each position above the profile (m; negative below)."""
    p = np.asarray(polyline, float)
    pos = np.asarray(positions, float)
    return pos[:, 1] - np.interp(pos[:, 0], p[:, 0], p[:, 1])


class JointGauge:
    """Joint closure (m, closing positive) from a band of discs of thickness `band` (m) on
    each side of the profile, chosen at construction; the zero is the state then."""

    def __init__(self, world, polyline, upper, band: float):
        if band <= 0:
            raise JointlabError(f"gauge band must be > 0, got {band}")
        pos = world.positions
        h = height_above(polyline, pos)
        up = np.asarray(upper, bool)
        self.upper = np.nonzero(up & (h > 0) & (h <= band))[0]
        self.lower = np.nonzero(~up & (h < 0) & (h >= -band))[0]
        for name, idx in (("above", self.upper), ("below", self.lower)):
            if idx.size < MIN_BAND:
                raise JointlabError(
                    f"closure gauge: only {idx.size} discs within {band * 1e3:.3g} mm {name} "
                    f"the joint (need {MIN_BAND}); widen loading.gauge_band"
                )
        self._y0 = pos[:, 1].copy()
        r = world.radii
        self.heights = {}
        self._fit = {}
        for name, idx in (("upper", self.upper), ("lower", self.lower)):
            # The surface discs reach the profile (|h| <= r, 5% margin for the seating).
            surface = idx[np.abs(h[idx]) <= SURFACE_MARGIN * r[idx]]
            h_e = float(h[surface].mean()) if surface.size else 0.0
            self.heights[name] = h_e
            self._fit[name] = self._design(h[idx], h_e)

    @staticmethod
    def _design(h: np.ndarray, at: float) -> np.ndarray:
        # The fitted line's value at height `at` is this row times the displacements.
        pinv = np.linalg.pinv(np.column_stack([np.ones_like(h), h]))
        return pinv[0] + at * pinv[1]

    def displacements(self, world) -> tuple[float, float]:
        """Vertical displacement (m, up positive) of each band extrapolated to the joint:
        (upper, lower)."""
        u = world.positions[:, 1] - self._y0
        return (
            float(self._fit["upper"] @ u[self.upper]),
            float(self._fit["lower"] @ u[self.lower]),
        )

    def __call__(self, world) -> float:
        a_up, a_lo = self.displacements(world)
        return a_lo - a_up


def joint_contact_closures(
    world, upper, law: SmoothJointConfig, section_scale: float = 1.0
) -> np.ndarray:
    """Closure (m) of every active contact across the joint, from its normal force Fn =
    A sigma(delta) with A = 2 s sj_rmul min(r1, r2) (s the joint's section factor):
    delta = sigma^-1(Fn / A). With joint-side checking on (the default) these are exactly the
    joint's smooth-joint contacts."""
    c = world.contacts()
    up = np.asarray(upper, bool)
    across = up[c["a"]] != up[c["b"]]
    r = world.radii
    area = section_scale * 2 * law.sj_rmul * np.minimum(r[c["a"][across]], r[c["b"][across]])
    return law_closure(law, c["normal_force"][across] / area)


def joint_normal_force(world, upper) -> float:
    """Vertical force (N/m, compression positive) the lower block pushes the upper one with,
    summed over the contacts across the joint: the force the joint transmits, free of the
    platens' contact chatter."""
    c = world.contacts()
    up = np.asarray(upper, bool)
    a_up, b_up = up[c["a"]], up[c["b"]]
    # contacts()["force"] acts on b; on the upper disc it is +force where b is the upper one.
    sign = np.where(b_up & ~a_up, 1.0, np.where(a_up & ~b_up, -1.0, 0.0))
    return float(sign @ c["force"][:, 1])
