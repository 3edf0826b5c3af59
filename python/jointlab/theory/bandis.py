"""Barton-Bandis closure hyperbola (Bandis, Lumsden & Barton 1983; the improved shear box
genesis study, section 3.4).

With closure delta >= 0 (the joint closing, compression positive), initial normal stiffness
k_ni (Pa/m) and maximum closure V_m (m)::

    sigma_n = k_ni delta / (1 - delta / V_m)                 (0 <= delta < V_m)
    delta   = sigma_n V_m / (k_ni V_m + sigma_n)
    k_n     = d sigma_n / d delta = k_ni / (1 - delta / V_m)^2 = k_ni (1 + sigma_n / (k_ni V_m))^2

The improved shear box genesis study distinguishes V_m in this hyperbola ("compression displacement
limit" delta_lim) from the closure actually measured in the lab (delta_max); ``v_m`` here is the
former.

The smooth joint's closure law (docs/models/smooth_joint.md; the improved shear box genesis
study, section 3.2) follows the hyperbola
up to the maximum allowed closure d_max < V_m and the joint-wall stiffness k_wall beyond::

    sigma_n = k_ni d_max / (1 - d_max / V_m) + k_wall (delta - d_max)      (delta > d_max)

(:func:`capped_closure_stress`, :func:`capped_closure_from_stress`; its strain energy per area,
the integral of sigma_n over the closure, :func:`capped_closure_energy`). :func:`fit_hyperbola` fits
(k_ni, V_m) to a measured closure curve by Bandis' linearisation delta / sigma = 1/k_ni -
delta / (k_ni V_m).
"""

from __future__ import annotations

import numpy as np

from jointlab.theory._validate import CriterionError, as_array, non_negative, out, positive


def closure_stress(closure, *, k_ni: float, v_m: float):
    """Normal stress (Pa) at ``closure`` (m)."""
    d = non_negative(closure, "closure")
    k, v = float(positive(k_ni, "k_ni")), float(positive(v_m, "v_m"))
    if np.any(d >= v):
        raise CriterionError(
            f"closure must stay below the maximum closure v_m = {v:g} m, got {closure!r}"
        )
    return out(k * d / (1.0 - d / v))


def closure_from_stress(normal_stress, *, k_ni: float, v_m: float):
    """Closure (m) at ``normal_stress`` (Pa); tends to v_m as the stress grows."""
    s = non_negative(normal_stress, "normal_stress")
    k, v = float(positive(k_ni, "k_ni")), float(positive(v_m, "v_m"))
    return out(s * v / (k * v + s))


def tangent_stiffness(*, k_ni: float, v_m: float, normal_stress=None, closure=None):
    """Tangent normal stiffness k_n (Pa/m) at a given normal stress or closure (give one)."""
    k, v = float(positive(k_ni, "k_ni")), float(positive(v_m, "v_m"))
    if (normal_stress is None) == (closure is None):
        raise CriterionError("give exactly one of normal_stress and closure")
    if closure is not None:
        d = non_negative(closure, "closure")
        if np.any(d >= v):
            raise CriterionError(f"closure must stay below v_m = {v:g} m, got {closure!r}")
        return out(k / (1.0 - d / v) ** 2)
    s = non_negative(normal_stress, "normal_stress")
    return out(k * (1.0 + s / (k * v)) ** 2)


def _capped(k_ni, v_m, k_wall, d_max):
    k, v = float(positive(k_ni, "k_ni")), float(positive(v_m, "v_m"))
    kw, dm = float(positive(k_wall, "k_wall")), float(positive(d_max, "d_max"))
    if not dm < v:
        raise CriterionError(f"d_max = {dm:g} m must be below v_m = {v:g} m")
    return k, v, kw, dm, k * dm / (1.0 - dm / v)


def capped_closure_stress(closure, *, k_ni: float, v_m: float, k_wall: float, d_max: float):
    """Normal stress (Pa) of the smooth joint's closure law at ``closure`` (m): the hyperbola up
    to ``d_max``, the joint-wall stiffness ``k_wall`` (Pa/m) beyond."""
    d = non_negative(closure, "closure")
    k, v, kw, dm, s_max = _capped(k_ni, v_m, k_wall, d_max)
    dh = np.minimum(d, dm)
    return out(np.where(d <= dm, k * dh / (1.0 - dh / v), s_max + kw * (d - dm)))


def capped_closure_from_stress(
    normal_stress, *, k_ni: float, v_m: float, k_wall: float, d_max: float
):
    """Closure (m) of the smooth joint's closure law at ``normal_stress`` (Pa): the inverse of
    :func:`capped_closure_stress`."""
    s = non_negative(normal_stress, "normal_stress")
    k, v, kw, dm, s_max = _capped(k_ni, v_m, k_wall, d_max)
    return out(np.where(s <= s_max, s * v / (k * v + s), dm + (s - s_max) / kw))


def capped_closure_energy(closure, *, k_ni: float, v_m: float, k_wall: float, d_max: float):
    """Strain energy per area (J/m^2) of the smooth joint's closure law at ``closure`` (m): the
    integral of :func:`capped_closure_stress` from 0, k_ni V_m^2 (-u - ln(1 - u)) with
    u = delta / V_m on the hyperbola, then sigma(d_max) e + k_wall e^2 / 2, e = delta - d_max."""
    d = non_negative(closure, "closure")
    k, v, kw, dm, s_max = _capped(k_ni, v_m, k_wall, d_max)
    u = np.minimum(d, dm) / v
    hyp = k * v * v * (-u - np.log1p(-u))
    e = np.maximum(d - dm, 0.0)
    return out(hyp + s_max * e + 0.5 * kw * e * e)


def fit_hyperbola(closure, normal_stress, *, start_stress: float = 0.0, iterations: int = 20):
    """Fit (k_ni, v_m) of the hyperbola to a measured loading curve; returns (k_ni, v_m).

    ``closure`` is measured from the state at ``start_stress`` (Pa; a seating load), so the
    hyperbola's own closure there, delta_0 = closure_from_stress(start_stress), is added to it
    before the fit: delta = closure + delta_0, then the least-squares line delta / sigma =
    a + b delta gives k_ni = 1 / a and v_m = -a / b (Bandis et al. 1983's linearisation), and
    delta_0 is updated from the new fit until it settles. v_m is inf when the curve does not
    stiffen (b >= 0, or V_m over 1e9 times the largest closure). Points with sigma <=
    start_stress are left out.
    """
    d = as_array(closure, "closure").ravel()
    s = as_array(normal_stress, "normal_stress").ravel()
    if d.shape != s.shape:
        raise CriterionError("closure and normal_stress must have the same length")
    s0 = float(non_negative(start_stress, "start_stress"))
    keep = s > s0
    d, s = d[keep], s[keep]
    if d.size < 3:
        raise CriterionError(f"need at least 3 points above start_stress {s0:g} Pa to fit")
    d0 = 0.0
    for _ in range(iterations):
        delta = d + d0
        b, a = np.polyfit(delta, delta / s, 1)
        if a <= 0:
            raise CriterionError("the curve has no positive initial stiffness: cannot fit")
        k = 1.0 / a
        # No measurable stiffening (V_m a billion times the largest closure): a linear joint.
        v = -a / b if b < 0 and -a / b < 1e9 * float(np.max(delta)) else np.inf
        d0_new = s0 / k if not np.isfinite(v) else s0 * v / (k * v + s0)
        if abs(d0_new - d0) <= 1e-12 * max(abs(d0_new), 1e-30):
            break
        d0 = d0_new
    return float(k), float(v)
