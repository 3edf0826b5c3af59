"""Barton's JRC-JCS criterion, Barton-Bandis scale corrections and the peak dilation angle.

Peak shear strength (Barton 1973; Barton & Choubey 1977; eq. 1 of the soft gypsum joint
study), compression
positive::

    tau = sigma_n tan( phi + JRC log10(JCS / sigma_n) )

with phi = phi_b (basic friction angle, fresh joints) or phi_r (residual, weathered joints;
Barton & Choubey 1977 estimate phi_r = (phi_b - 20 deg) + 20 deg r / R from Schmidt rebounds).
Check (the soft gypsum joint study): JRC 16.8, JCS 4.42 MPa, phi_b 37.5 deg give 0.572, 1.124, 1.884
MPa at sigma_n = 0.4, 1, 2 MPa.

Scale corrections (Barton & Bandis 1982), lab length L0 to field length Ln::

    JRC_n = JRC_0 (Ln / L0)^(-0.02 JRC_0)      JCS_n = JCS_0 (Ln / L0)^(-0.03 JRC_0)

Peak dilation angle (Barton & Choubey 1977; Barton 1986): d_n = JRC log10(JCS / sigma_n) / M,
with damping coefficient M = 2 for the usual case (M = 1 at very low stress).
"""

from __future__ import annotations

import numpy as np

from jointlab.theory._validate import CriterionError, angle_deg, as_array, out, positive


def _friction_deg(phi_b_deg, phi_r_deg) -> np.ndarray:
    if (phi_b_deg is None) == (phi_r_deg is None):
        raise CriterionError(
            "give exactly one of phi_b_deg (fresh joint) and phi_r_deg "
            "(weathered joint, residual angle)"
        )
    if phi_b_deg is not None:
        return angle_deg(phi_b_deg, "phi_b_deg")
    return angle_deg(phi_r_deg, "phi_r_deg")


def mobilised_roughness_deg(normal_stress, *, jrc: float, jcs: float):
    """The roughness term JRC log10(JCS / sigma_n), degrees."""
    s = positive(normal_stress, "normal_stress")
    c = positive(jcs, "jcs")
    r = as_array(jrc, "jrc")
    if np.any(r < 0) or np.any(r > 20):
        raise CriterionError(f"jrc must lie between 0 and 20, got {jrc!r}")
    return r * np.log10(c / s)


def barton_peak_shear_strength(
    normal_stress,
    *,
    jrc: float,
    jcs: float,
    phi_b_deg: float | None = None,
    phi_r_deg: float | None = None,
):
    """Peak shear strength (Pa) at ``normal_stress`` (Pa, compression positive).

    ``jcs`` in Pa. Scalars give a float, arrays an array. The criterion is meant for
    sigma_n < JCS (above it the roughness term turns negative) and a total friction angle
    below about 70 deg (Barton 1976); both are the caller's to respect.
    """
    phi = _friction_deg(phi_b_deg, phi_r_deg)
    total = phi + mobilised_roughness_deg(normal_stress, jrc=jrc, jcs=jcs)
    if np.any(total >= 90.0):
        raise CriterionError(
            f"phi + JRC log10(JCS/sigma_n) reaches {np.max(total):.1f} deg "
            "(>= 90): normal stress far too low for this JRC and JCS"
        )
    return out(np.asarray(normal_stress, dtype=np.float64) * np.tan(np.radians(total)))


def residual_friction_angle_deg(phi_b_deg: float, r: float, R: float) -> float:
    """phi_r = (phi_b - 20) + 20 r / R (Barton & Choubey 1977): r, R Schmidt rebound numbers
    on the weathered joint wall and on fresh rock."""
    phi_b = float(angle_deg(phi_b_deg, "phi_b_deg"))
    r_, big_r = float(positive(r, "r")), float(positive(R, "R"))
    return phi_b - 20.0 + 20.0 * r_ / big_r


def scale_corrected(
    jrc0: float, jcs0: float, lab_length: float, field_length: float
) -> tuple[float, float]:
    """(JRC_n, JCS_n) for a joint of ``field_length`` from lab values at ``lab_length`` (m)
    (Barton & Bandis 1982). JCS keeps the unit it was given in."""
    j0 = float(as_array(jrc0, "jrc0"))
    if not 0 <= j0 <= 20:
        raise CriterionError(f"jrc0 must lie between 0 and 20, got {jrc0!r}")
    c0 = float(positive(jcs0, "jcs0"))
    ratio = float(positive(field_length, "field_length")) / float(
        positive(lab_length, "lab_length")
    )
    return j0 * ratio ** (-0.02 * j0), c0 * ratio ** (-0.03 * j0)


def peak_dilation_angle_deg(normal_stress, *, jrc: float, jcs: float, m: float = 2.0):
    """Peak dilation angle d_n = JRC log10(JCS / sigma_n) / M, degrees (Barton & Choubey 1977)."""
    mm = float(positive(m, "m"))
    return out(mobilised_roughness_deg(normal_stress, jrc=jrc, jcs=jcs) / mm)
