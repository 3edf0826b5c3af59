"""The validation cases: what each measures, what it is compared with, where that value comes
from, and the tolerance.

A case is one :class:`Check` on one run. Its ``measure`` and (where it is not a constant) its
``expected`` read the runs' results, {run name: :class:`Result`}. ``rule`` says how the measured
value m is held against the expected e: ``"rel"`` |m - e| <= tol |e|; ``"abs"`` |m - e| <= tol;
``"at_most"`` m <= e (1 + tol); ``"at_least"`` m >= e (1 - tol). The tolerances are what
docs/validation.md promises a user: 5% for sliding friction and dilation rates, 10% for peaks
against Patton, Barton and the lab, 2% for the servo, 3% for closure against its law.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

import jointlab.validate.measures as m
import jointlab.validate.runs as r
from jointlab.theory import barton_peak_shear_strength

PLANAR_MU = (0.45, 0.7, 0.9)
PLANAR_STRESS = (0.5e6, 2e6, 7e6)
SAWTOOTH_ANGLES = (15.0, 20.0, 25.0)
K_CNS = 1e9
PSI = 10.0
# The soft gypsum joint study's lab peaks (its Table 3 / Fig. 9) at 0.4, 1 and 2 MPa.
GYPSUM_LAB = {0.4e6: 0.56e6, 1e6: 1.135e6, 2e6: 1.82e6}
GYPSUM = "the soft gypsum joint study, lab direct shear tests"


@dataclass(frozen=True)
class Result:
    """A finished run: its history (history.csv) and summary (summary.json)."""

    history: pd.DataFrame
    summary: dict


Results = dict[str, Result]


@dataclass(frozen=True)
class Check:
    case: str
    group: str
    run: str
    measure: Callable[[pd.DataFrame, dict], float]
    expected: float | Callable[[Results], float]
    rule: str
    tolerance: float
    source: str

    def value(self, results: Results) -> float:
        res = results[self.run]
        return float(self.measure(res.history, res.summary))

    def expected_value(self, results: Results) -> float:
        e = self.expected
        return float(e(results) if callable(e) else e)

    def passed(self, value: float, e: float) -> bool:
        t = self.tolerance
        if not (math.isfinite(value) and math.isfinite(e)):
            return False
        if self.rule == "rel":
            return abs(value - e) <= t * abs(e)
        if self.rule == "abs":
            return abs(value - e) <= t
        if self.rule == "at_most":
            return value <= e * (1 + t)
        if self.rule == "at_least":
            return value >= e * (1 - t)
        raise ValueError(f"unknown rule {self.rule!r}")


def _servo(run: r.LabRun) -> Check:
    return Check(
        f"servo {run.name}",
        "servo",
        run.name,
        lambda h, s: m.servo_error(h),
        0.0,
        "abs",
        0.02,
        "the shear test's promise: CNL within 2% of sigma_n0, CNS within 2% of its range",
    )


def planar_cases(size: str, *, quick: bool) -> tuple[list[r.LabRun], list[Check]]:
    if quick:
        grid = [("soft", 0.7, 1e6, "cut"), ("stiff", 0.7, 1e6, "cut")]
    else:
        grid = [
            (k, mu, s, method)
            for k in ("soft", "stiff")
            for mu in PLANAR_MU
            for s in PLANAR_STRESS
            for method in ("cut", "shear_box")
        ]
    start = r.PLANAR_SHEAR[size] / 2
    lab, checks = [], []
    for k, mu, s, method in grid:
        run = r.planar(size, k, mu, s, method)
        lab.append(run)
        coulomb = "Coulomb friction of the set sj_fric: tau = mu sigma_n"
        checks += [
            Check(
                f"planar slides at mu sigma_n: {run.name}",
                "planar sliding",
                run.name,
                lambda h, _s, mu=mu: m.sliding_ratio(h, mu, start),
                1.0,
                "rel",
                0.05,
                coulomb + f" (mean tau / mu sigma_n past {start * 1e3:g} mm)",
            ),
            Check(
                f"planar peak at most 5% above mu sigma_n: {run.name}",
                "planar peak",
                run.name,
                lambda h, _s, ref=mu * s: m.peak_ratio(h, ref),
                1.0,
                "at_most",
                0.05,
                coulomb + " (largest sampled tau over mu sigma_n0)",
            ),
            _servo(run),
        ]
    return lab, checks


def sawtooth_cases(size: str, *, quick: bool) -> tuple[list[r.LabRun], list[Check]]:
    angles = (20.0,) if quick else SAWTOOTH_ANGLES
    lab, checks = [], []
    for angle in angles:
        run = r.sawtooth(size, angle)
        lab.append(run)
        patton = 0.3e6 * math.tan(math.atan(0.7) + math.radians(angle))
        checks += [
            Check(
                f"saw-tooth {angle:g} deg peak at Patton",
                "saw-tooth",
                run.name,
                lambda h, _s, p=patton: m.peak_ratio(h, p),
                1.0,
                "rel",
                0.10,
                "Patton (1966): tau = sigma_n tan(phi_b + i), phi_b = atan(sj_fric)",
            ),
            Check(
                f"saw-tooth {angle:g} deg dilates at tan i",
                "saw-tooth",
                run.name,
                lambda h, _s: m.dilation_rate(h, 0.3e-3),
                math.tan(math.radians(angle)),
                "rel",
                0.05,
                "the block rides up the tooth faces: dv/du = tan i (slope past 0.3 mm)",
            ),
            _servo(run),
        ]
    # CNS on the 20 deg teeth: the servo's law and a peak at least the CNL one.
    cns = r.sawtooth(size, 20.0, k_cns=K_CNS)
    lab.append(cns)
    cnl_name = r.sawtooth(size, 20.0).name
    checks += [
        _servo(cns),
        Check(
            "CNS peak at least the CNL peak (20 deg saw-tooth)",
            "CNS",
            cns.name,
            lambda h, _s: m.peak(h),
            lambda res, n=cnl_name: m.peak(res[n].history),
            "at_least",
            0.0,
            f"dilation against a spring raises sigma_n, so tau too (compared with {cnl_name})",
        ),
    ]
    return lab, checks


def dilation_cases(size: str) -> tuple[list[r.LabRun], list[Check]]:
    cnl, cns = r.dilating(size, PSI), r.dilating(size, PSI, k_cns=K_CNS)
    t = math.tan(math.radians(PSI))
    start = r.PLANAR_SHEAR[size] / 2
    checks = [
        Check(
            f"planar joint with psi = {PSI:g} deg dilates at tan psi under CNL",
            "dilation angle",
            cnl.name,
            lambda h, _s: m.dilation_rate(h, start),
            t,
            "rel",
            0.05,
            f"the smooth joint's dilation angle sj_da (Mas Ivars et al. 2011): slope past "
            f"{start * 1e3:g} mm",
        ),
        Check(
            f"planar joint with psi = {PSI:g} deg under CNS: d sigma_n / du = k_cns tan psi",
            "dilation angle",
            cns.name,
            lambda h, _s: _stress_rate(h, start),
            K_CNS * t,
            "rel",
            0.05,
            "CNS (the CNS roughness study's eq. 16) with a dilation angle",
        ),
        _servo(cnl),
        _servo(cns),
    ]
    return [cnl, cns], checks


def _stress_rate(h: pd.DataFrame, start: float) -> float:
    """Least-squares slope of the normal stress against the shear displacement past start."""
    x = h[h.shear_displacement_m >= start]
    return float(np.polyfit(x.shear_displacement_m, x.normal_stress_pa, 1)[0])


def closure_cases(size: str) -> tuple[list[r.LabRun], list[Check]]:
    run = r.closure(size)
    check = Check(
        "joint closure follows its Barton-Bandis law",
        "closure",
        run.name,
        lambda _h, s: abs(s["set_law_max_deviation_fraction"]),
        0.0,
        "abs",
        0.03,
        "Bandis et al. (1983): sigma_n = k_ini delta / (1 - delta / V_m), the set law",
    )
    return [run], [check]


def gypsum_cases() -> tuple[list[r.LabRun], list[Check]]:
    lab, checks = [], []
    for stress, peak in GYPSUM_LAB.items():
        run = r.gypsum(stress)
        lab.append(run)
        checks += [
            Check(
                f"soft gypsum joint at {stress / 1e6:g} MPa against the lab",
                "soft gypsum joint",
                run.name,
                lambda h, _s: m.peak(h),
                peak,
                "rel",
                0.10,
                GYPSUM,
            ),
            Check(
                f"soft gypsum joint at {stress / 1e6:g} MPa against Barton",
                "soft gypsum joint",
                run.name,
                lambda h, _s: m.peak(h),
                lambda _res, s=stress: barton_peak_shear_strength(
                    s, jrc=16.8, jcs=4.42e6, phi_b_deg=37.5
                ),
                "rel",
                0.10,
                "Barton & Choubey (1977), JRC 16.8, JCS 4.42 MPa, phi_b 37.5 deg",
            ),
            _servo(run),
        ]
    return lab, checks


def all_cases(size: str, *, quick: bool) -> tuple[list[r.LabRun], list[Check]]:
    """The runs and checks of the quick set or the full set, in order."""
    parts = [planar_cases(size, quick=quick), sawtooth_cases(size, quick=quick)]
    parts.append(dilation_cases(size))
    parts.append(closure_cases(size))
    if not quick:
        parts.append(gypsum_cases())
    lab = [run for p in parts for run in p[0]]
    checks = [c for p in parts for c in p[1]]
    return lab, checks
