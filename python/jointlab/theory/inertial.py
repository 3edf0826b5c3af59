"""Inertial number of a sheared granular assembly (GDR MiDi 2004; da Cruz et al. 2005).

    I = gamma_dot d sqrt(rho / P)

with shear rate gamma_dot (1/s), mean particle diameter d (m), particle density rho (kg/m^3) and
confining pressure P (Pa). I << 1 is quasi-static; jointlab warns above 1e-3, where the
joint geometry study places the transition to dense flow (its own tests ran at I = 2.7e-5).
"""

from __future__ import annotations

import math

from jointlab.theory._validate import non_negative, positive

QUASI_STATIC_LIMIT = 1e-3
"""Above this a test is not quasi-static enough; its peak depends on the loading rate."""


def inertial_number(shear_rate: float, diameter: float, density: float, pressure: float) -> float:
    """I = gamma_dot d sqrt(rho / P), dimensionless."""
    g = float(non_negative(shear_rate, "shear_rate"))
    d = float(positive(diameter, "diameter"))
    rho = float(positive(density, "density"))
    p = float(positive(pressure, "pressure"))
    return g * d * math.sqrt(rho / p)


def is_quasi_static(i: float, limit: float = QUASI_STATIC_LIMIT) -> bool:
    """True if inertial number ``i`` is at or below ``limit``."""
    return float(i) <= limit
