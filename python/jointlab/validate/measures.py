"""Numbers read off a shear run's history (history.csv), the way the validation cases define
them. Every window is stated in shear displacement (m) of the moving half since shearing
started."""

from __future__ import annotations

import numpy as np
import pandas as pd


def sliding_ratio(h: pd.DataFrame, mu: float, start: float) -> float:
    """Mean of tau / (mu sigma_n) from ``start`` to the end, sigma_n the measured normal
    stress of each sample."""
    x = h[h.shear_displacement_m >= start]
    return float((x.shear_stress_pa / (mu * x.normal_stress_pa)).mean())


def peak_ratio(h: pd.DataFrame, reference: float) -> float:
    """The largest sampled shear stress over ``reference`` (Pa)."""
    return float(h.shear_stress_pa.max() / reference)


def peak(h: pd.DataFrame) -> float:
    """The largest sampled shear stress (Pa)."""
    return float(h.shear_stress_pa.max())


def dilation_rate(h: pd.DataFrame, start: float) -> float:
    """Least-squares slope of the normal displacement (dilation positive) against the shear
    displacement from ``start`` to the end."""
    x = h[h.shear_displacement_m >= start]
    return float(np.polyfit(x.shear_displacement_m, x.normal_displacement_m, 1)[0])


def servo_error(h: pd.DataFrame) -> float:
    """How far the normal stress strayed from the servo's target during shearing: the largest
    |sigma_n - target| over sigma_n0 under CNL (a constant target), over the range the target
    swept under CNS (sigma_n0 + k_cns delta_n; the CNS roughness study's eq. 16)."""
    sn, target = h.normal_stress_pa.to_numpy(), h.normal_stress_target_pa.to_numpy()
    span = float(np.ptp(target))
    scale = span if span > 1e-6 * abs(target[0]) else abs(float(target[0]))
    return float(np.max(np.abs(sn - target)) / scale)
