"""Constant normal stiffness (CNS) boundary (eq. 16 of the CNS roughness study; Indraratna et al.
2015).

d sigma_n = k_cns d delta_n, so from the start of shearing::

    sigma_n = sigma_n0 + k_cns delta_n

Compression positive; delta_n is the normal displacement of the joint, positive for dilation
(opening), so a dilating joint pushes against the spring and its normal stress rises. CNL is the
special case k_cns = 0. The CNS roughness study used k_cns = 0.5, 1 and 1.5 GPa/m from sigma_n0 =
0.5 MPa.
"""

from __future__ import annotations

from jointlab.theory._validate import as_array, non_negative, out


def cns_normal_stress(delta_n, *, sigma_n0: float, k_cns: float):
    """Normal stress (Pa) after normal displacement ``delta_n`` (m, dilation positive).

    Not clipped at zero: a negative result means the joint would need tension to keep
    contact, which the caller should report rather than hide.
    """
    d = as_array(delta_n, "delta_n")
    s0 = float(non_negative(sigma_n0, "sigma_n0"))
    k = float(non_negative(k_cns, "k_cns"))
    return out(s0 + k * d)
