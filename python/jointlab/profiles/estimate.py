"""Roughness estimators. Each one states the sampling interval it assumes and resamples to it.

Z2 (Myers 1962; Tse & Cruden 1979), after removing the least-squares line:

    Z2 = sqrt( sum_i (y_{i+1} - y_i)^2 / ((N - 1) dx^2) )

Z2 depends on dx, so a JRC correlation is only valid at the interval it was fitted at:

- Tse & Cruden (1979), Barton's profiles digitised at 0.05 in = 1.27 mm:
  JRC = 32.2 + 32.47 log10 Z2. Public codes misprint the slope as 32.37 or 34.27.
- Yu & Vayssade (1991): JRC = 60.32 Z2 - 4.51 (0.25 mm), 61.79 Z2 - 3.47 (0.5 mm),
  64.22 Z2 - 2.31 (1.0 mm).
- PHV inverse (Le et al. 2018; eq. 2 of the soft gypsum joint study): JRC = ln(sigma_PHV / 0.0277) /
  0.0687, with sigma_PHV the standard deviation (mm) of height differences at 0.25 mm.

Resampling is linear interpolation (:meth:`Profile.resample`). Interpolating a profile that was
digitised more coarsely than an estimator's interval adds no roughness, so such estimates are
lower bounds; :func:`estimate_all` records that in ``notes``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from jointlab.profiles.generate import PHV_A_MM, PHV_B, PHV_SPACING_M
from jointlab.profiles.profile import Profile, ProfileError

TSE_CRUDEN_SPACING_M = 1.27e-3
"""0.05 inch: the interval Tse & Cruden (1979) digitised Barton's standard profiles at."""
TSE_CRUDEN = (32.2, 32.47)
"""(intercept, slope) of JRC = a + b log10 Z2 (Tse & Cruden 1979; slope tested, see module)."""
YU_VAYSSADE: dict[float, tuple[float, float]] = {
    0.25e-3: (60.32, -4.51),
    0.5e-3: (61.79, -3.47),
    1.0e-3: (64.22, -2.31),
}
"""sampling interval (m) -> (slope, intercept) of JRC = a Z2 + b (Yu & Vayssade 1991)."""


DEFAULT_MAX_SPACING_M = PHV_SPACING_M
"""Coarsest interval z2 and rms_m use when no spacing is given (see :func:`analysis_spacing`)."""


def analysis_spacing(profile: Profile) -> float:
    """Interval z2 and rms_m use by default: the profile's mean spacing, at most 0.25 mm.

    The cap matters for CAD polylines that hold only the vertices of a shape (a saw-tooth drawn
    as 21 points): sampling the drawn piecewise-linear shape finely measures the shape, while
    the vertices alone would not (their RMS height would be that of peaks and valleys only).
    Interpolating finer never changes a piecewise-linear profile's slopes, so a profile
    digitised at 1 mm gets the same Z2 at 0.25 mm.
    """
    return min(profile.mean_spacing, DEFAULT_MAX_SPACING_M)


def _on_grid(profile: Profile, spacing: float | None) -> Profile:
    # Kept as is when already uniform at the wanted interval (no interpolation round-off).
    if spacing is None:
        spacing = analysis_spacing(profile)
    if profile.is_uniform() and math.isclose(profile.mean_spacing, spacing, rel_tol=1e-9):
        return profile
    return profile.resample(spacing)


def z2(profile: Profile, spacing: float | None = None) -> float:
    """Z2 (root-mean-square first derivative) at ``spacing`` metres, after detrending.

    ``spacing=None`` uses :func:`analysis_spacing` (own spacing, at most 0.25 mm).
    Dimensionless; a saw-tooth of angle i gives tan(i) exactly when its vertices fall on the
    grid.
    """
    p = _on_grid(profile, spacing).detrended()
    dx = p.mean_spacing
    dy = np.diff(p.y)
    return float(math.sqrt(np.sum(dy * dy) / ((len(p) - 1) * dx * dx)))


def jrc_tse_cruden(profile: Profile) -> float:
    """JRC = 32.2 + 32.47 log10 Z2 with Z2 at 1.27 mm (Tse & Cruden 1979); nan if flat."""
    z = z2(profile, TSE_CRUDEN_SPACING_M)
    a, b = TSE_CRUDEN
    return a + b * math.log10(z) if z > 0 else math.nan


def jrc_yu_vayssade(profile: Profile, spacing: float = 0.5e-3) -> float:
    """JRC = a Z2 + b at one of 0.25, 0.5 or 1.0 mm (Yu & Vayssade 1991)."""
    key = _yv_key(spacing)
    a, b = YU_VAYSSADE[key]
    return a * z2(profile, key) + b


def jrc_yu_vayssade_all(profile: Profile) -> dict[str, float]:
    """Yu & Vayssade JRC at each of its intervals, keyed ``"0.25mm"``, ``"0.5mm"``, ``"1.0mm"``."""
    return {_mm_label(s): jrc_yu_vayssade(profile, s) for s in YU_VAYSSADE}


def phv_sigma_estimate(profile: Profile) -> float:
    """Standard deviation (m) of the height differences at 0.25 mm (Le et al. 2018).

    The mean difference is removed (ddof = 1), which is the same as detrending by the chord, so
    a linear trend does not change it.
    """
    p = _on_grid(profile, PHV_SPACING_M)
    return float(np.std(np.diff(p.y), ddof=1))


def jrc_phv(profile: Profile) -> float:
    """Inverse of the PHV relation (soft gypsum joint study, eq. 2): JRC = ln(sigma_PHV / 0.0277 mm)
    / 0.0687; nan if flat."""
    s_mm = phv_sigma_estimate(profile) * 1e3
    return math.log(s_mm / PHV_A_MM) / PHV_B if s_mm > 0 else math.nan


def rms_height(profile: Profile, spacing: float | None = None) -> float:
    """Root-mean-square height (m) about the least-squares line, on a uniform grid
    (``spacing=None``: :func:`analysis_spacing`).

    The grid matters for unevenly digitised profiles: a plain mean over points would weight
    densely digitised stretches more.
    """
    p = _on_grid(profile, spacing).detrended()
    return float(np.sqrt(np.mean(p.y * p.y)))


def max_angle_deg(profile: Profile) -> float:
    """Steepest segment inclination (deg, absolute) relative to the least-squares line.

    Computed on the points as given, with no resampling: resampling could cut a peak and lower
    the angle. A saw-tooth of angle i gives i exactly.
    """
    p = profile.detrended()
    return float(np.max(np.abs(p.segment_angles_deg)))


@dataclass(frozen=True)
class RoughnessEstimate:
    """Every estimator for one profile. ``sampling_interval_m`` is the interval z2 and rms_m
    used (:func:`analysis_spacing`); each JRC correlation uses its own interval, and
    ``jrc_yu_vayssade`` maps ``"0.25mm"``, ``"0.5mm"``, ``"1.0mm"`` to its three fits."""

    z2: float
    jrc_tse_cruden: float
    jrc_yu_vayssade: dict[str, float]
    jrc_phv: float
    rms_m: float
    max_angle_deg: float
    sampling_interval_m: float
    points: int
    length_m: float
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict:
        """Plain JSON-ready dict; undefined values (a flat profile's log) become None."""

        def clean(v):
            if isinstance(v, dict):
                return {k: clean(u) for k, u in v.items()}
            if isinstance(v, float) and not math.isfinite(v):
                return None
            return v

        return {k: clean(getattr(self, k)) for k in self.__dataclass_fields__}


def estimate_all(profile: Profile) -> RoughnessEstimate:
    """All estimators at once (see the module docstring for each one's interval)."""
    if not isinstance(profile, Profile):
        raise ProfileError(f"expected a Profile, got {type(profile).__name__}")
    native = profile.mean_spacing
    used = analysis_spacing(profile)
    notes = []
    coarse = sorted(
        {s for s in (PHV_SPACING_M, *YU_VAYSSADE, TSE_CRUDEN_SPACING_M) if native > s * (1 + 1e-6)}
    )
    if coarse:
        notes.append(
            f"profile points are {native * 1e3:.4g} mm apart on average, coarser than "
            + ", ".join(f"{s * 1e3:g} mm" for s in coarse)
            + "; interpolation adds no roughness between points, so if they sample a rougher "
            "surface (rather than being the vertices of the exact shape) those estimates are "
            "lower bounds"
        )
    if not profile.is_uniform():
        notes.append(
            f"profile is unevenly spaced; z2 and rms_m use a uniform grid every {used * 1e3:.4g} mm"
        )

    def attempt(name: str, fn, *args) -> float:
        # A profile too short for one interval still gets every other estimate.
        try:
            return fn(profile, *args)
        except ProfileError as e:
            notes.append(f"{name}: not computed ({e})")
            return math.nan

    return RoughnessEstimate(
        z2=z2(profile),
        jrc_tse_cruden=attempt("Tse & Cruden", jrc_tse_cruden),
        jrc_yu_vayssade={
            _mm_label(s): attempt(f"Yu & Vayssade {_mm_label(s)}", jrc_yu_vayssade, s)
            for s in YU_VAYSSADE
        },
        jrc_phv=attempt("PHV", jrc_phv),
        rms_m=rms_height(profile),
        max_angle_deg=max_angle_deg(profile),
        sampling_interval_m=used,
        points=len(profile),
        length_m=profile.length,
        notes=notes,
    )


def _yv_key(spacing: float) -> float:
    for s in YU_VAYSSADE:
        if math.isclose(spacing, s, rel_tol=1e-6):
            return s
    raise ProfileError(
        f"Yu & Vayssade (1991) give JRC at 0.25, 0.5 and 1.0 mm only, not {spacing * 1e3:g} mm"
    )


def _mm_label(spacing: float) -> str:
    return {0.25e-3: "0.25mm", 0.5e-3: "0.5mm", 1.0e-3: "1.0mm"}[spacing]
