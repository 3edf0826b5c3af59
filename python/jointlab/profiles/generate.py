"""Profile generators: PHV random profiles from a JRC, regular and irregular saw-tooth, sinusoid.

PHV (profile height variation; Le et al. 2018, eq. 2 of the soft gypsum joint study): the height
differences between neighbouring points 0.25 mm apart are i.i.d. normal with mean 0 and standard
deviation

    sigma_PHV = 0.0277 exp(0.0687 JRC)   [mm, at 0.25 mm spacing]

so a profile is their running sum. The soft gypsum joint study built its 100 mm profile from 400
points (399 differences, so 99.75 mm); here ``length`` is the exact length and the point count
follows (100 mm at 0.25 mm gives 401 points).

Saw-tooth asperities (the improved shear box genesis and CNS roughness studies): symmetric
triangular teeth of base b and angle i, height h = (b / 2) tan i, so every facet has slope +-tan i
and Z2 = tan i exactly.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

import numpy as np

from jointlab.profiles.profile import Profile, ProfileError

# Steeper asperities than this are refused by no law of geometry but by every rock: a tooth of
# 80 deg is almost six times as high as half its base, a blade no joint wall holds. Such a
# profile is generated (a test may want it), with a warning that it is probably a typo.
STEEP_ASPERITY_DEG = 80.0

# More points than this is no joint profile but a mistake in its length or spacing (a 1 m
# profile at 0.25 mm has 4,001): refused before the arrays are made.
MAX_POINTS = 10_000_000

PHV_SPACING_M = 0.25e-3
"""Sampling interval the PHV relation was fitted at (Le et al. 2018)."""
PHV_A_MM = 0.0277
"""sigma_PHV at JRC 0, millimetres (eq. 2 of the soft gypsum joint study)."""
PHV_B = 0.0687
"""Exponent of the PHV relation per JRC unit (eq. 2 of the soft gypsum joint study)."""


def phv_sigma(jrc: float) -> float:
    """sigma_PHV in metres at 0.25 mm spacing for a JRC (soft gypsum joint study eq. 2, in mm
    there)."""
    jrc = _finite(jrc, "jrc")
    return PHV_A_MM * math.exp(PHV_B * jrc) * 1e-3


def phv_profile(
    jrc: float,
    length: float = 0.1,
    *,
    seed: int | None = None,
    rng: np.random.Generator | None = None,
    spacing: float = PHV_SPACING_M,
    level: bool = False,
) -> Profile:
    """Random profile with a given JRC by the PHV method (Le et al. 2018; soft gypsum joint study
    eq. 2).

    ``length`` in metres; starts at (0, 0). ``seed`` (or an explicit ``rng``) makes it
    reproducible. ``level=True`` subtracts the straight line from the start to the end point so
    the end lies at zero elevation too (a level joint): it adds the same constant to every
    height difference, which leaves their standard deviation, and so the PHV JRC, unchanged.

    ``spacing`` other than 0.25 mm scales sigma with sqrt(spacing / 0.25 mm), i.e. treats the
    profile as the same random walk sampled more or less often; the relation itself was fitted
    at 0.25 mm, which is why that is the default.
    """
    if not 0.0 <= _finite(jrc, "jrc") <= 20.0:
        raise ProfileError(f"jrc must lie between 0 and 20 (the Barton scale), got {jrc}")
    length = _positive(length, "length")
    spacing = _positive(spacing, "spacing")
    n = _point_count(length, spacing)
    if n < 3:
        raise ProfileError(f"length {length} m at spacing {spacing} m gives fewer than 3 points")
    if rng is not None and seed is not None:
        raise ProfileError("give either seed or rng, not both")
    if seed is not None and seed < 0:
        raise ProfileError(f"seed must be a non-negative integer, got {seed}")
    gen = rng if rng is not None else np.random.default_rng(seed)
    sigma = phv_sigma(jrc) * math.sqrt(spacing / PHV_SPACING_M)
    steps = gen.normal(0.0, sigma, size=n - 1)
    y = np.concatenate([[0.0], np.cumsum(steps)])
    x = np.linspace(0.0, spacing * (n - 1), n)
    if level:
        y = y - y[-1] * (x / x[-1])
    return Profile(x, y)


def sawtooth_profile(
    angle_deg: float,
    base: float | None = None,
    *,
    count: int | None = None,
    length: float | None = None,
    spacing: float | None = None,
) -> Profile:
    """Regular symmetric saw-tooth: ``count`` teeth of base ``base`` (m) and angle ``angle_deg``.

    Give two of ``base``, ``count`` and ``length`` (length = count * base); with only ``base``
    one tooth is made, with only ``length`` an error asks for the other. Without ``spacing``
    the profile holds only the vertices (exact geometry); with it, the teeth are sampled every
    ``spacing`` m, which keeps Z2 = tan(i) exactly when ``spacing`` divides base / 2.
    """
    base, count = _teeth(base, count, length)
    return irregular_sawtooth_profile([angle_deg] * count, base, spacing=spacing)


def irregular_sawtooth_profile(
    angles_deg: Sequence[float],
    base: float = 0.01,
    *,
    spacing: float | None = None,
    repeat: int = 1,
) -> Profile:
    """Saw-tooth whose teeth have the given angles in order, all of base ``base`` (m).

    The improved shear box genesis study placed 10, 20 and 30 deg asperities in order; ``repeat``
    repeats the sequence. Each tooth is symmetric (rise then fall at the same angle), so heights
    differ between teeth and every tooth starts and ends at y = 0.
    """
    angles = [float(a) for a in angles_deg] * int(repeat)
    if not angles:
        raise ProfileError("give at least one asperity angle")
    for k, a in enumerate(angles):
        if not (math.isfinite(a) and 0.0 <= a < 90.0):
            raise ProfileError(f"asperity angle {k + 1} is {a} deg; it must be in [0, 90)")
    steep = [k + 1 for k, a in enumerate(angles) if a > STEEP_ASPERITY_DEG]
    if steep:
        warnings.warn(
            f"asperity angle {angles[steep[0] - 1]:g} deg (tooth {steep[0]}) is steeper than "
            f"{STEEP_ASPERITY_DEG:g} deg: no rock joint has such teeth; is it a typo?",
            stacklevel=2,
        )
    base = _positive(base, "base")
    xs, ys = [0.0], [0.0]
    for k, a in enumerate(angles):
        h = 0.5 * base * math.tan(math.radians(a))
        xs += [(k + 0.5) * base, (k + 1) * base]
        ys += [h, 0.0]
    prof = Profile(xs, ys)
    return prof if spacing is None else _sample_exact(prof, _positive(spacing, "spacing"))


def sinusoid_profile(
    amplitude: float,
    wavelength: float,
    length: float,
    *,
    spacing: float = PHV_SPACING_M,
    phase_deg: float = 0.0,
) -> Profile:
    """y = amplitude sin(2 pi x / wavelength + phase), sampled every ``spacing`` m over ``length``.

    The steepest slope is 2 pi amplitude / wavelength; its Z2 tends to that over sqrt(2).
    """
    amplitude = _finite(amplitude, "amplitude")
    wavelength = _positive(wavelength, "wavelength")
    length = _positive(length, "length")
    spacing = _positive(spacing, "spacing")
    n = _point_count(length, spacing)
    x = np.linspace(0.0, length, max(n, 3))
    y = amplitude * np.sin(2.0 * math.pi * x / wavelength + math.radians(phase_deg))
    return Profile(x, y)


def _sample_exact(prof: Profile, spacing: float) -> Profile:
    # Sample a piecewise-linear profile on a uniform grid; vertices that fall on the grid are
    # hit exactly because the grid is built from integer multiples, not accumulated sums.
    n = _point_count(prof.length, spacing) - 1
    if not math.isclose(n * spacing, prof.length, rel_tol=1e-9):
        raise ProfileError(
            f"spacing {spacing} m does not divide the profile length "
            f"{prof.length} m into whole intervals"
        )
    x = prof.x[0] + prof.length * np.arange(n + 1) / n
    return Profile(x, np.interp(x, prof.x, prof.y))


def tooth_count(base: float, length: float) -> int:
    """How many saw-tooth teeth of ``base`` (m) make ``length`` (m); a ProfileError unless a
    whole number (at least one) does."""
    base, length = _positive(base, "base"), _positive(length, "length")
    if not 2 * length / base < MAX_POINTS:  # two vertices per tooth
        raise ProfileError(
            f"length {length:.4g} m of {base:.4g} m teeth is {length / base:.3g} teeth, more "
            f"than {MAX_POINTS // 2:,}: check the length and base units"
        )
    count = int(round(length / base))
    if count < 1 or not math.isclose(count * base, length, rel_tol=1e-6):
        raise ProfileError(f"length {length} m is not a whole number of {base} m teeth")
    return count


def _teeth(base: float | None, count: int | None, length: float | None) -> tuple[float, int]:
    if base is not None and count is not None and length is not None:
        if not math.isclose(base * count, length, rel_tol=1e-9):
            raise ProfileError(f"base {base} m x count {count} != length {length} m")
    if base is not None and count is None:
        if length is None:
            return _positive(base, "base"), 1
        return _positive(base, "base"), tooth_count(base, length)
    if count is not None:
        if int(count) < 1:
            raise ProfileError(f"tooth count must be at least 1, got {count}")
        if base is not None:
            return _positive(base, "base"), int(count)
        if length is not None:
            return _positive(length, "length") / int(count), int(count)
    raise ProfileError("a saw-tooth needs the tooth base, or the count and the length")


def _point_count(length: float, spacing: float) -> int:
    """Points of a profile sampled every ``spacing`` over ``length`` (both > 0)."""
    n = length / spacing + 1
    if not n <= MAX_POINTS:
        raise ProfileError(
            f"length {length:.4g} m at spacing {spacing:.4g} m gives {n:.3g} points, more than "
            f"{MAX_POINTS:,}: check the length and spacing units"
        )
    return int(round(length / spacing)) + 1


def _finite(v: float, name: str) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ProfileError(f"{name} must be a number, got {v!r}") from None
    if not math.isfinite(f):
        raise ProfileError(f"{name} must be finite, got {v!r}")
    return f


def _positive(v: float, name: str) -> float:
    f = _finite(v, name)
    if f <= 0:
        raise ProfileError(f"{name} must be positive, got {v!r}")
    return f
