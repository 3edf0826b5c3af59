"""Reading a lab test's curves: peak, secant modulus, Poisson's ratio, stopping rules.

Conventions: stresses and strains compression positive (rock mechanics). Lateral strain of a
compressed specimen is therefore negative (it widens), and Poisson's ratio is
nu = -eps_lateral / eps_axial.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from jointlab.errors import JointlabError


def _curve(x, y, names: tuple[str, str]) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.ndim != 1 or x.shape != y.shape:
        raise JointlabError(f"{names[0]} and {names[1]} must be 1-D arrays of the same length")
    if x.size < 2:
        raise JointlabError(f"need at least 2 samples of {names[1]}, got {x.size}")
    return x, y


def peak(x, y) -> tuple[int, float, float]:
    """Index, x and y of the largest y (the first one if it repeats)."""
    x, y = _curve(x, y, ("x", "y"))
    i = int(np.argmax(y))
    return i, float(x[i]), float(y[i])


def secant_at_fraction(strain, stress, fraction: float = 0.5) -> tuple[float, float, float]:
    """Secant modulus at `fraction` of the peak stress on the pre-peak branch.

    Returns (modulus, strain, stress) at that point, interpolating linearly between samples.
    This is the E50 that Potyondy & Cundall (2004) and most lab standards report for UCS.
    """
    if not 0.0 < fraction <= 1.0:
        raise JointlabError(f"fraction must be in (0, 1], got {fraction}")
    eps, sig = _curve(strain, stress, ("strain", "stress"))
    ip, _, sp = peak(eps, sig)
    target = fraction * sp
    if sp <= 0:
        raise JointlabError("the stress never rose above zero: no modulus to measure")
    # First crossing of the target on the way up.
    above = np.nonzero(sig[: ip + 1] >= target)[0]
    k = int(above[0])
    if k == 0:
        e_at = eps[0] if sig[0] == 0 else eps[0] * target / sig[0]
    else:
        s0, s1 = sig[k - 1], sig[k]
        w = (target - s0) / (s1 - s0)
        e_at = eps[k - 1] + w * (eps[k] - eps[k - 1])
    if e_at <= 0:
        raise JointlabError("non-positive strain at the secant point: is the strain zeroed?")
    return target / e_at, float(e_at), float(target)


def poisson_at_strain(axial_strain, lateral_strain, at_axial: float) -> float:
    """Secant Poisson's ratio -eps_lat / eps_ax at the given axial strain (interpolated)."""
    ea, el = _curve(axial_strain, lateral_strain, ("axial_strain", "lateral_strain"))
    if at_axial <= 0:
        raise JointlabError(f"axial strain for Poisson's ratio must be > 0, got {at_axial}")
    order = np.argsort(ea, kind="stable")
    lat = float(np.interp(at_axial, ea[order], el[order]))
    return -lat / at_axial


class StopRule(Protocol):
    """What a platen loop asks after each sample: why to stop now, or None to go on."""

    def reason(self, strain: float, stress: float, peak_stress: float) -> str | None: ...


@dataclass(frozen=True)
class PostPeakStop:
    """Stop once the stress has fallen to `drop_fraction` of its peak after the peak, or
    when the strain passes `max_strain`, whichever comes first. No stress-drop stop is taken
    before `min_strain`: the first samples carry only the noise of the platens settling onto
    the specimen, whose "peak" means nothing."""

    drop_fraction: float = 0.7
    max_strain: float = 0.02
    min_strain: float = 5e-4

    def __post_init__(self):
        if not 0.0 < self.drop_fraction < 1.0:
            raise JointlabError(f"stop.drop_fraction must be in (0, 1), got {self.drop_fraction}")
        if not self.max_strain > 0.0:
            raise JointlabError(f"stop.max_strain must be > 0, got {self.max_strain}")
        if not 0.0 <= self.min_strain < self.max_strain:
            raise JointlabError(
                f"stop.min_strain must be in [0, max_strain), got {self.min_strain}"
            )

    def reason(self, strain: float, stress: float, peak_stress: float) -> str | None:
        """Why the test should stop now, or None to go on."""
        if strain >= self.max_strain:
            return f"strain limit {self.max_strain:g} reached"
        if (
            strain >= self.min_strain
            and peak_stress > 0
            and stress <= self.drop_fraction * peak_stress
        ):
            return f"stress fell to {self.drop_fraction:g} of the peak"
        return None
