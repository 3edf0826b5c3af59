"""Jennings' criterion for non-persistent joints (Jennings 1970; eqs. 1-4 of the non-persistent
joint study).

Joint persistence eta = L_j / (L_j + L_r) (joint length over joint plus rock-bridge length).
The joint (c_j, phi_j) and the intact bridges (c_0, phi_0) are weighted by length::

    tan(phi) = eta tan(phi_j) + (1 - eta) tan(phi_0)
    c        = eta c_j + (1 - eta) c_0
    tau      = eta (sigma tan(phi_j) + c_j) + (1 - eta)(sigma tan(phi_0) + c_0)

so eta = 0 gives the intact strength and eta = 1 the joint strength. Compression positive.
"""

from __future__ import annotations

import math

from jointlab.theory._validate import CriterionError, angle_deg, as_array, non_negative, out


def persistence(joint_length: float, bridge_length: float) -> float:
    """eta = L_j / (L_j + L_r) (non-persistent joint study, eq. 1)."""
    lj = float(non_negative(joint_length, "joint_length"))
    lr = float(non_negative(bridge_length, "bridge_length"))
    if lj + lr <= 0:
        raise CriterionError("joint_length + bridge_length must be positive")
    return lj / (lj + lr)


def _eta(value) -> float:
    eta = float(as_array(value, "persistence"))
    if not 0.0 <= eta <= 1.0:
        raise CriterionError(f"persistence must lie in [0, 1], got {value!r}")
    return eta


def jennings_parameters(
    persistence: float,
    *,
    c_joint: float,
    phi_joint_deg: float,
    c_intact: float,
    phi_intact_deg: float,
) -> tuple[float, float]:
    """Equivalent (cohesion Pa, friction angle deg) of the shear plane (non-persistent joint study,
    eqs. 2, 3)."""
    eta = _eta(persistence)
    cj, c0 = float(non_negative(c_joint, "c_joint")), float(non_negative(c_intact, "c_intact"))
    tj = math.tan(math.radians(float(angle_deg(phi_joint_deg, "phi_joint_deg"))))
    t0 = math.tan(math.radians(float(angle_deg(phi_intact_deg, "phi_intact_deg"))))
    return eta * cj + (1 - eta) * c0, math.degrees(math.atan(eta * tj + (1 - eta) * t0))


def jennings_shear_strength(
    normal_stress,
    persistence: float,
    *,
    c_joint: float,
    phi_joint_deg: float,
    c_intact: float,
    phi_intact_deg: float,
):
    """Shear strength (Pa) of the plane at ``normal_stress`` (Pa) (non-persistent joint study, eq.
    4)."""
    eta = _eta(persistence)
    s = as_array(normal_stress, "normal_stress")
    tj = math.tan(math.radians(float(angle_deg(phi_joint_deg, "phi_joint_deg"))))
    t0 = math.tan(math.radians(float(angle_deg(phi_intact_deg, "phi_intact_deg"))))
    cj, c0 = float(non_negative(c_joint, "c_joint")), float(non_negative(c_intact, "c_intact"))
    return out(eta * (s * tj + cj) + (1 - eta) * (s * t0 + c0))
