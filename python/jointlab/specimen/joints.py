"""Joints in a specimen: placing a profile across it, checking that it fits, and
adding it to the world.

A joint is a polyline across the specimen: a rough profile, a saw-tooth, an inclined segment.
Adding it to a world (the engine's ``add_joint``) records every disc's side of it and re-makes
the contacts across it as smooth joints (removing any bond); with joint-side checking (on by
default) every contact that forms across it later is a smooth joint too. The "cut" method adds it to
a generated specimen; shear box genesis (the improved shear box genesis study) generates the two
blocks apart against the profile (:func:`shear_box_divider` checks the profile for it) and adds the
joint to the test world before any bond goes in.
"""

from __future__ import annotations

import numpy as np

from jointlab.engine import EngineError, World
from jointlab.errors import JointlabError
from jointlab.profiles import Profile
from jointlab.specimen.config import PackingConfig
from jointlab.specimen.divider import Divider
from jointlab.specimen.genesis import Specimen
from jointlab.specimen.joint_config import BlockSizes, SmoothJointConfig

# Relative slack on the specimen width when a profile is compared with it (round-off of mm).
WIDTH_SLACK = 1e-9
# A profile this many times longer (or shorter) than the specimen is wide is probably in
# another unit than it was read in (mm read as m is a factor 1000).
UNIT_SUSPECT = 10.0
# Discs across a block at its thinnest, at least (as PackingConfig asks of the whole specimen).
MIN_DISCS_ACROSS = 2


class JointError(JointlabError):
    """A joint that does not fit the specimen; the message names the field and says by how
    much."""


def profile_polyline(
    profile: Profile,
    width: float,
    height: float,
    *,
    level: float | None = None,
    source: str | None = None,
) -> np.ndarray:
    """The profile as a polyline across a width x height rectangle: x from its left edge to
    its right edge (a longer profile is cut at the right edge, so the polyline's ends are the
    joint's ends on the specimen's sides), its mean elevation at `level` (default
    mid-height). Raises JointError when it is shorter than the specimen or leaves it; a
    profile off by a unit factor (mm read as m) is named by its length, with ``source`` (where
    its unit came from, for a file) saying what to change."""
    ratio = profile.length / width
    unit_hint = f"; {source}" if source is not None else ""
    if profile.length < width * (1 - WIDTH_SLACK):
        question = f" (is it in m but read as mm?{unit_hint})" if ratio < 1 / UNIT_SUSPECT else ""
        raise JointError(
            f"joint.profile: the profile is {profile.length * 1e3:.4g} mm long, shorter than the "
            f"specimen width {width * 1e3:.4g} mm: a joint must cross the specimen{question}"
        )
    level = 0.5 * height if level is None else level
    x = profile.x - profile.x[0]
    y = profile.y - profile.y.mean() + level
    pts = _clip(np.column_stack([x, y]), width)
    lo, hi = pts[:, 1].min(), pts[:, 1].max()
    if lo <= 0 or hi >= height:
        spans = (
            f"spans y = {lo * 1e3:.4g} to {hi * 1e3:.4g} mm, outside the specimen (0 to "
            f"{height * 1e3:.4g} mm)"
        )
        if ratio > UNIT_SUSPECT:
            raise JointError(
                f"joint.profile: the profile is {_length(profile.length)} long, {ratio:.4g} "
                f"times the specimen width ({width * 1e3:.4g} mm), and {spans}: is it in mm but "
                f"read as m?{unit_hint}"
            )
        raise JointError(
            f"joint.profile: the profile {spans}: lower its amplitude or move joint.level"
        )
    return pts


def _length(metres: float) -> str:
    return f"{metres:.4g} m" if metres >= 1.0 else f"{metres * 1e3:.4g} mm"


def place_profile(
    profile: Profile,
    specimen: Specimen,
    *,
    level: float | None = None,
) -> np.ndarray:
    """:func:`profile_polyline` across a generated rectangular specimen."""
    if specimen.shape != "rectangle":
        raise JointError("joint: only rectangular specimens take a joint across them")
    return profile_polyline(profile, specimen.width, specimen.height, level=level)


def _clip(pts: np.ndarray, width: float) -> np.ndarray:
    """Points of an x-increasing polyline from x = 0 up to x = width, ending at x = width."""
    keep = pts[:, 0] < width * (1 - WIDTH_SLACK)
    end = [width, float(np.interp(width, pts[:, 0], pts[:, 1]))]
    return np.vstack([pts[keep], end])


def shear_box_divider(
    polyline,
    packing: PackingConfig,
    *,
    lower: BlockSizes | None = None,
    upper: BlockSizes | None = None,
) -> Divider:
    """Check a polyline ((N, 2), m) as the temporary wall of shear box genesis across the
    packing's rectangle and return the divider with each block's radius range (default: the
    packing's). Raises JointError naming the field: a polyline that crosses itself or turns
    back (the blocks must lie above and below a profile y(x)), does not cross the specimen or
    leaves it, a block too thin for two of its largest discs across, packing regions (the
    blocks take their place)."""
    if packing.shape != "rectangle":
        raise JointError("joint: only rectangular specimens take a joint across them")
    if packing.regions:
        raise JointError(
            "packing.regions: shear box genesis makes its own two blocks (their radius ranges "
            "are joint.lower and joint.upper); remove the regions or use joint.method = 'cut'"
        )
    width, height = packing.size
    pts = np.asarray(polyline, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
        raise JointError(
            f"joint.profile: the polyline must be an (N >= 2, 2) array, got shape {pts.shape}"
        )
    if not np.all(np.isfinite(pts)):
        raise JointError("joint.profile: the polyline has a coordinate that is not a finite number")
    dx = np.diff(pts[:, 0])
    if np.any(dx <= 0):
        hit = _self_intersection(pts)
        if hit is not None:
            raise JointError(
                f"joint.profile: segments {hit[0]} and {hit[1]} of the polyline intersect: a "
                "joint must not cross itself"
            )
        k = int(np.flatnonzero(dx <= 0)[0]) + 1
        raise JointError(
            f"joint.profile: x does not increase at point {k} ({pts[k, 0] * 1e3:.4g} mm after "
            f"{pts[k - 1, 0] * 1e3:.4g} mm): shear box genesis needs the joint as a profile y(x) "
            "with x increasing, so that one block lies above it and one below"
        )
    if pts[0, 0] > width * WIDTH_SLACK or pts[-1, 0] < width * (1 - WIDTH_SLACK):
        raise JointError(
            f"joint.profile: the polyline spans x = {pts[0, 0] * 1e3:.4g} to "
            f"{pts[-1, 0] * 1e3:.4g} mm; it must cross the specimen (x = 0 to "
            f"{width * 1e3:.4g} mm)"
        )
    keep = pts[:, 0] > width * WIDTH_SLACK
    start = [0.0, float(np.interp(0.0, pts[:, 0], pts[:, 1]))]
    pts = _clip(np.vstack([start, pts[keep]]), width)
    lo, hi = pts[:, 1].min(), pts[:, 1].max()
    if lo <= 0 or hi >= height:
        raise JointError(
            f"joint.profile: the polyline spans y = {lo * 1e3:.4g} to {hi * 1e3:.4g} mm, "
            f"outside the specimen (0 to {height * 1e3:.4g} mm)"
        )
    ranges = block_ranges(packing, lower, upper)
    div = Divider(pts, ranges["lower"][1:], ranges["upper"][1:])
    for name, (thick, x) in zip(("lower", "upper"), div.thinnest(height), strict=True):
        given, _, r_max = ranges[name]
        if 2 * MIN_DISCS_ACROSS * r_max > thick:
            field = f"joint.{name}.r_max" if given else f"packing.r_max (the {name} block's range)"
            raise JointError(
                f"{field}: {r_max * 1e3:.4g} mm is too large for the {name} block, "
                f"{thick * 1e3:.4g} mm thick at its thinnest (x = {x * 1e3:.4g} mm): it needs "
                f"{MIN_DISCS_ACROSS} discs across, r_max <= "
                f"{thick / (2 * MIN_DISCS_ACROSS) * 1e3:.4g} mm (or move joint.level)"
            )
    return div


def block_ranges(
    packing: PackingConfig, lower: BlockSizes | None, upper: BlockSizes | None
) -> dict[str, tuple[bool, float, float]]:
    """Each shear box block's radius range, by block name: (whether the joint gives it, else
    it is the packing's; r_min; r_max)."""
    out = {}
    for name, sizes in (("lower", lower), ("upper", upper)):
        src = packing if sizes is None else sizes
        out[name] = (sizes is not None, float(src.r_min), float(src.r_max))
    return out


def _self_intersection(pts: np.ndarray) -> tuple[int, int] | None:
    """The first pair of non-adjacent segments that meet (proper crossings and touches), or
    None. Only asked of a polyline whose x turns back (one with increasing x cannot cross
    itself), so its O(N^2) cost is paid for the message only."""
    a, b = pts[:-1], pts[1:]
    s = len(a)

    def orient(p, q, r):
        return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (
            r[..., 0] - p[..., 0]
        )

    for i in range(s - 2):
        j = np.arange(i + 2, s)
        d1, d2 = orient(a[i], b[i], a[j]), orient(a[i], b[i], b[j])
        d3, d4 = orient(a[j], b[j], a[i]), orient(a[j], b[j], b[i])
        meet = (d1 * d2 <= 0) & (d3 * d4 <= 0)
        # Collinear but disjoint segments pass the sign test; their boxes must overlap too.
        lo_i, hi_i = np.minimum(a[i], b[i]), np.maximum(a[i], b[i])
        lo_j, hi_j = np.minimum(a[j], b[j]), np.maximum(a[j], b[j])
        meet &= np.all((lo_j <= hi_i) & (lo_i <= hi_j), axis=-1)
        if np.any(meet):
            return i, int(j[np.argmax(meet)])
    return None


def check_max_closure(law: SmoothJointConfig, smallest: dict[str, float]) -> None:
    """Refuse a Barton-Bandis maximum allowed closure that is not below the smallest particle
    diameter (docs/models/smooth_joint.md; the improved shear box genesis study,
    section 3.2): past it the joint closes by more
    than a disc across before the joint-wall stiffness takes over, and discs pass through the
    joint. ``smallest`` maps the config field of each radius range's r_min to its value (m)."""
    if law.sj_bb_dmax is None:
        return
    field, r_min = min(smallest.items(), key=lambda kv: kv[1])
    if not law.sj_bb_dmax < 2.0 * r_min:
        raise JointError(
            f"joint.law.sj_bb_dmax: {law.sj_bb_dmax * 1e3:.4g} mm is not below the smallest "
            f"particle diameter, {2 * r_min * 1e3:.4g} mm ({field}): a closure that large lets "
            "discs pass through the joint; lower sj_bb_dmax or use larger discs"
        )


def add_joint(world: World, polyline, joint: SmoothJointConfig, *, law: str = "joint") -> int:
    """Define the smooth-joint law `law` in `world` and add the joint along `polyline`;
    returns its index. The engine's refusals (a self-intersecting polyline) become
    JointErrors."""
    try:
        joint.engine_law().define(world, law)
        return world.add_joint(np.asarray(polyline, dtype=float), law)
    except EngineError as e:
        raise JointError(f"joint: {e}") from None


def cut_joint(specimen: Specimen, polyline, joint: SmoothJointConfig, *, law: str = "joint") -> int:
    """Cut a joint along `polyline` ((N, 2), m) into the specimen; returns its index.

    Bonds across it are removed and the contacts across it become smooth joints of law `law`.
    The packing as cut is the joint's reference (its two surfaces, unloaded): in the geometric
    closure a pair's closure is its discs' approach along the joint normal since the cut
    (docs/models/smooth_joint.md, "Reference surfaces").
    """
    pts = np.asarray(polyline, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise JointError(f"joint: the polyline must be an (N, 2) array, got shape {pts.shape}")
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    if hi[0] <= 0 or lo[0] >= specimen.width or hi[1] <= 0 or lo[1] >= specimen.height:
        raise JointError("joint: the polyline lies entirely outside the specimen")
    check_max_closure(joint, {"the specimen's smallest disc": specimen.r_min})
    j = add_joint(specimen.world, pts, joint, law=law)
    specimen.world.set_joint_reference(j)
    return j
