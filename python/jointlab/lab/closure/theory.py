"""What a closure test of a discrete smooth joint should measure.

Each contact across the joint carries Fn = A sigma_j(delta) (docs/models/smooth_joint.md): A = 2 s
lambda min(r1, r2) (t = 1 m, s the joint's section factor, 1 for PFC's sections), sigma_j the
set closure law, delta the closure since that pair touched.
If the two blocks approach each other by D without deforming, pair i, touching at approach D_i,
has delta_i = c_i (D - D_i), c_i the vertical component of the joint normal at its contact,
and the platen stress is

    sigma(D) = (1 / L) sum_i c_i A_i sigma_j(c_i (D - D_i)),   over the pairs with D > D_i,

L the joint's projected length. Two things make this differ from the set law sigma_j(D) itself:

- the area fraction phi = sum A_i / L of the pairs in contact at the start is not 1 (a cut
  random packing has 1.2-1.4 with lambda = 1: a disc row touches across more than once per
  diameter), which scales the initial stiffness to phi k_ini and leaves V_m as it is;
- pairs at a gap D_i > 0 come into contact as the joint closes (closures of a few tenths of a disc
  radius are what the improved shear box genesis study's parameters give), which stiffens the curve
  further.

Only where the sections tile the joint (phi = 1, e.g. two aligned rows of equal discs) and no
pair closes a gap does the curve equal the set law. :class:`RigidBlockClosure` evaluates the
sum for a specimen from the positions and forces at the start of loading; the blocks' own
deformation is what the closure gauge (:mod:`jointlab.lab.closure.joint_gauge`) removes.

That is PFC's incremental closure (``sj_closure = "incremental"``). In the geometric closure
(the default; docs/models/smooth_joint.md, "Closure modes") a pair's closure is not counted from
the moment it touches but is the two blocks' own: its extent overlap along its joint normal
n_j, g = r_a + r_b - (x_b - x_a) . n_j, less the offset o it had at the joint's reference
surfaces (a cut joint: the packing as cut), delta = g - o. A rigid approach D then closes every
pair by n_y D alike, and a pair at a gap carries its share W of A sigma_j(delta) as soon as it
comes within its reach (0.05 of its smaller radius) beyond touching, W rising smoothly to 1 at
touching. :class:`GeometricRigidBlockClosure` evaluates

    sigma(D) = (1 / L) sum_i n_y,i W_i(D) A_i sigma_j(delta_i + n_y,i D),

and, for a joint without a reference (shear box genesis: o = 0, the ramp over the lateral window,
W(s / g), whose force has the gradient terms of docs/models/smooth_joint.md), the vertical
component of that force. :func:`rigid_block_closure` picks the sum that the law's closure mode
calls for.
"""

from __future__ import annotations

import copy

import numpy as np

from jointlab.errors import JointlabError
from jointlab.specimen.joint_config import SmoothJointConfig
from jointlab.theory.bandis import (
    capped_closure_energy,
    capped_closure_from_stress,
    capped_closure_stress,
)

# A referenced pair's reach beyond touching, as a fraction of its smaller radius (the engine's
# smooth joint, ramp.rs `REACH`).
REACH = 0.05


def _bb(law: SmoothJointConfig) -> dict[str, float]:
    return dict(k_ni=law.sj_bb_kini, v_m=law.sj_bb_vm, k_wall=law.sj_bb_kwall, d_max=law.sj_bb_dmax)


def law_stress(law: SmoothJointConfig, closure) -> np.ndarray:
    """Normal stress (Pa) of the set closure law at ``closure`` (m); 0 where it is open."""
    d = np.maximum(np.asarray(closure, float), 0.0)
    if law.barton_bandis:
        return np.asarray(capped_closure_stress(d, **_bb(law)), float)
    return law.sj_kn * d


def law_closure(law: SmoothJointConfig, stress) -> np.ndarray:
    """Closure (m) of the set closure law at normal ``stress`` (Pa, compression positive)."""
    s = np.maximum(np.asarray(stress, float), 0.0)
    if law.barton_bandis:
        return np.asarray(capped_closure_from_stress(s, **_bb(law)), float)
    return s / law.sj_kn


def law_energy(law: SmoothJointConfig, closure) -> np.ndarray:
    """Strain energy per area (J/m^2) of the set closure law at ``closure`` (m); 0 where open."""
    d = np.maximum(np.asarray(closure, float), 0.0)
    if law.barton_bandis:
        return np.asarray(capped_closure_energy(d, **_bb(law)), float)
    return 0.5 * law.sj_kn * d * d


def _normal(polyline: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Unit normal (pointing up, into the upper block) of the polyline segment over each x,
    as (M, 2)."""
    p = np.asarray(polyline, float)
    seg = np.clip(np.searchsorted(p[:, 0], x) - 1, 0, len(p) - 2)
    d = p[seg + 1] - p[seg]
    n = np.column_stack([-d[:, 1], d[:, 0]]) / np.hypot(d[:, 0], d[:, 1])[:, None]
    return np.where(n[:, 1:2] < 0, -n, n)


def _vertical_normal(polyline: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Vertical component of the unit joint normal of the polyline segment over each x."""
    p = np.asarray(polyline, float)
    seg = np.clip(np.searchsorted(p[:, 0], x) - 1, 0, len(p) - 2)
    d = p[seg + 1] - p[seg]
    return np.abs(d[:, 0]) / np.hypot(d[:, 0], d[:, 1])


def _near_joint(world, polyline, upper, law: SmoothJointConfig, length: float):
    """The discs a rigid approach can bring into contact across the joint: those within two
    largest diameters plus the largest closure the law allows before its wall (or ten times the
    mean disc for a linear joint) of it. Returns positions, radii, the polyline, the lower and
    upper ones' indices and that closure."""
    if length <= 0:
        raise JointlabError(f"joint length must be > 0, got {length}")
    pos, r = world.positions, world.radii
    up = np.asarray(upper, bool)
    poly = np.asarray(polyline, float)
    h = pos[:, 1] - np.interp(pos[:, 0], poly[:, 0], poly[:, 1])
    reach = law.sj_bb_vm if law.barton_bandis else 10 * float(r.mean())
    near = np.abs(h) <= 4 * float(r.max()) + reach
    return pos, r, poly, np.nonzero(near & ~up)[0], np.nonzero(near & up)[0], reach


class ClosureCurve:
    """A platen stress against block approach curve; :meth:`closure` inverts :meth:`stress`."""

    def stress(self, approach) -> np.ndarray:  # pragma: no cover - each sum defines it
        raise NotImplementedError

    def _open_approach(self) -> float:
        """An approach (m, <= 0) at which no pair carries load."""
        raise NotImplementedError

    def closure(self, stress) -> np.ndarray:
        """Block approach (m) at platen ``stress`` (Pa): the inverse of :meth:`stress`
        (bisection; the sum rises monotonically once any pair is loaded)."""
        s = np.atleast_1d(np.asarray(stress, float))
        lo = np.full(s.shape, self._open_approach() - 1e-9)
        hi = np.full(s.shape, 1e-6)
        for _ in range(200):  # bracket: the wall branch (or a linear law) grows without bound
            short = self.stress(hi) < s
            if not short.any():
                break
            hi[short] *= 2.0
        for _ in range(60):  # 2^-60 of the bracket: far below any measured closure
            mid = 0.5 * (lo + hi)
            below = self.stress(mid) < s
            lo = np.where(below, mid, lo)
            hi = np.where(below, hi, mid)
        out = 0.5 * (lo + hi)
        return out if np.ndim(stress) else float(out[0])

    def with_law(self, law: SmoothJointConfig) -> ClosureCurve:
        """The same pairs, where they stand now, under another closure law (the pairs' current
        closures, read when this sum was built, stay as they are)."""
        out = copy.copy(self)
        out.law = law
        return out


class RigidBlockClosure(ClosureCurve):
    """The closure curve a joint's contacts give when its two blocks approach rigidly.

    Built from the world as it is at the start of loading (``section_scale``: the joint's
    section factor, :meth:`JointedSpecimen.normalize_sections`): the pairs in contact across the
    joint (their closure delta_0 read back from their force through the law, so D_i =
    -delta_0 / c_i) and every other pair across that the approach can bring into contact
    (D_i from the geometry: the vertical gap at which the discs touch). Approach D is measured
    from that state, closing positive.
    """

    def __init__(
        self,
        world,
        polyline,
        upper,
        law: SmoothJointConfig,
        length: float,
        section_scale: float = 1.0,
    ):
        self.law, self.length = law, float(length)
        pos, r, poly, lo, hi, reach = _near_joint(world, polyline, upper, law, length)
        dx = pos[hi, 0][None, :] - pos[lo, 0][:, None]
        dy = pos[hi, 1][None, :] - pos[lo, 1][:, None]
        rs = r[lo][:, None] + r[hi][None, :]
        ok = np.abs(dx) < rs
        touch = dy - np.sqrt(np.where(ok, rs * rs - dx * dx, 0.0))
        ok &= touch < reach
        il, iu = np.nonzero(ok)
        a, b = lo[il], hi[iu]
        d_form = np.maximum(touch[il, iu], 0.0)  # touching pairs not yet loaded close from 0
        x_mid = 0.5 * (pos[a, 0] + pos[b, 0])
        c = _vertical_normal(poly, x_mid)
        # Pairs in contact now: their closure so far, from the force the law gives them.
        con = world.contacts()
        ca, cb = con["a"], con["b"]
        up = np.asarray(upper, bool)
        across = up[ca] != up[cb]
        area_now = section_scale * 2 * law.sj_rmul * np.minimum(r[ca], r[cb])
        delta0 = law_closure(law, con["normal_force"][across] / area_now[across])
        key = {
            (min(i, j), max(i, j)): d
            for i, j, d in zip(ca[across].tolist(), cb[across].tolist(), delta0, strict=True)
        }
        loaded = np.zeros(a.size, bool)
        for k, (i, j) in enumerate(zip(a.tolist(), b.tolist(), strict=True)):
            d0 = key.get((min(i, j), max(i, j)))
            if d0 is not None and d0 > 0:
                d_form[k] = -d0 / c[k]
                loaded[k] = True
        self.area = section_scale * 2 * law.sj_rmul * np.minimum(r[a], r[b])
        self.cos = c
        self.d_form = d_form
        self.loaded = loaded
        self.pairs = np.column_stack([a, b])

    @property
    def area_fraction(self) -> float:
        """phi = sum A_i c_i / L over the pairs in contact at the start."""
        m = self.loaded | (self.d_form <= 0)
        return float((self.area[m] * self.cos[m]).sum() / self.length)

    def stress(self, approach) -> np.ndarray:
        """Platen stress (Pa) at block approach ``approach`` (m, from the start)."""
        d = np.atleast_1d(np.asarray(approach, float))
        delta = self.cos[None, :] * (d[:, None] - self.d_form[None, :])
        s = law_stress(self.law, delta) @ (self.area * self.cos) / self.length
        return s if np.ndim(approach) else float(s[0])

    def _open_approach(self) -> float:
        return float(min(self.d_form.min(initial=0.0), 0.0))


class GeometricRigidBlockClosure(ClosureCurve):
    """The closure curve a joint in the geometric closure gives when its two blocks approach
    rigidly (module docstring): every pair across the joint within reach of the approach, each
    with its closure now, delta_i = g_i - o_i (o_i from ``reference``, the joint's reference
    positions, or 0 without them), and its share W_i of its section as the approach brings its
    discs together. A pure approach slides no pair, so a dilation angle adds nothing.
    """

    def __init__(
        self,
        world,
        polyline,
        upper,
        law: SmoothJointConfig,
        length: float,
        section_scale: float = 1.0,
        reference=None,
    ):
        self.law, self.length = law, float(length)
        pos, r, poly, lo, hi, _ = _near_joint(world, polyline, upper, law, length)
        dx = pos[hi, 0][None, :] - pos[lo, 0][:, None]
        rs = r[lo][:, None] + r[hi][None, :]
        il, iu = np.nonzero(np.abs(dx) < rs * (1 + REACH))
        a, b = lo[il], hi[iu]
        self.referenced = reference is not None and len(reference) == len(r)
        n = _normal(poly, 0.5 * (pos[a, 0] + pos[b, 0]))
        self.rs = r[a] + r[b]
        self.dx = pos[b, 0] - pos[a, 0]
        self.dy = pos[b, 1] - pos[a, 1]
        self.n = n
        g0 = self.rs - (self.dx * n[:, 0] + self.dy * n[:, 1])
        offset = np.zeros(a.size)
        if self.referenced:
            ref = np.asarray(reference, float)
            d_ref = ref[b] - ref[a]
            offset = np.maximum(0.0, self.rs - (d_ref[:, 0] * n[:, 0] + d_ref[:, 1] * n[:, 1]))
        self.delta0 = g0 - offset
        self.g0 = g0
        self.reach = REACH * np.minimum(r[a], r[b])
        self.area = section_scale * 2 * law.sj_rmul * np.minimum(r[a], r[b])
        self.pairs = np.column_stack([a, b])

    def _share(self, approach: np.ndarray):
        """Per approach (rows) and pair (columns): the closure, and the vertical force each pair
        carries per unit of A sigma_j and per unit of A e_j (e_j the law's energy per area)."""
        d = approach[:, None]
        ny = self.n[None, :, 1]
        delta = self.delta0[None, :] + ny * d
        dy = self.dy[None, :] - d
        dist = np.hypot(self.dx[None, :], dy)
        s = self.rs[None, :] - dist
        if self.referenced:
            u = 1.0 + s / self.reach[None, :]
            on = (u > 0) & (delta > 0)
            w = _smoothstep(u)[0]
            return delta, np.where(on, w * ny, 0.0), 0.0
        g = self.g0[None, :] + ny * d
        on = (s > 0) & (delta > 0) & (g > 0)
        u = np.where(on, s / np.where(g > 0, g, 1.0), 0.0)
        w, dw = _smoothstep(u)
        # F_b = A [W sigma - e W' s / g^2] n_j + A [e W' / g] n, n = (x_b - x_a) / d.
        g_safe = np.where(on, g, 1.0)
        per_e = -dw * s / g_safe**2 * ny + dw / g_safe * dy / np.where(on, dist, 1.0)
        return delta, np.where(on, w * ny, 0.0), np.where(on, per_e, 0.0)

    def stress(self, approach) -> np.ndarray:
        """Platen stress (Pa) at block approach ``approach`` (m, from the start)."""
        d = np.atleast_1d(np.asarray(approach, float))
        delta, per_sigma, per_e = self._share(d)
        force = per_sigma * law_stress(self.law, delta) + per_e * law_energy(self.law, delta)
        s = force @ self.area / self.length
        return s if np.ndim(approach) else float(s[0])

    @property
    def area_fraction(self) -> float:
        """phi = sum A_i n_y,i / L over the pairs carrying load at the start, or about to: closed
        (delta >= 0) and touching, or within their reach where referenced (the pairs the
        engine's section normalisation counts, `World.normalize_joint_sections`)."""
        s = self.rs - np.hypot(self.dx, self.dy)
        within = s > -self.reach if self.referenced else s >= 0
        m = (self.delta0 >= 0) & within
        return float((self.area[m] * self.n[m, 1]).sum() / self.length)

    def _open_approach(self) -> float:
        return -float(self.rs.max(initial=0.0))


def _smoothstep(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """W(u) = u^2 (3 - 2 u) on [0, 1] (0 below, 1 above) and its derivative."""
    c = np.clip(u, 0.0, 1.0)
    return c * c * (3 - 2 * c), 6 * c * (1 - c)


def rigid_block_closure(
    world,
    polyline,
    upper,
    law: SmoothJointConfig,
    length: float,
    section_scale: float = 1.0,
    reference=None,
) -> ClosureCurve:
    """The rigid-block sum for the law's closure mode: :class:`GeometricRigidBlockClosure` in
    the geometric closure (``reference``: the joint's reference positions, ``World.
    joint_reference``; none or empty for a joint without them), :class:`RigidBlockClosure` in
    PFC's incremental one."""
    if law.sj_closure == "geometric":
        return GeometricRigidBlockClosure(
            world, polyline, upper, law, length, section_scale, reference
        )
    return RigidBlockClosure(world, polyline, upper, law, length, section_scale)


# Gauss-Newton on the logarithms of the micro k_ini and V_m: a step in each of 1e-4 (0.01%)
# for the Jacobian, far above the bisection's resolution and far below the corrections
# (which are tens of %). Weighted least squares with Lawson's weight update (each weight times
# its point's |residual|, renormalised), which moves the fit towards the smallest largest
# difference over the range, the measure the closure test reports.
CALIBRATION_STEP = 1e-4
CALIBRATION_ITERATIONS = 40


def calibrate_micro_law(
    world,
    polyline,
    upper,
    law: SmoothJointConfig,
    length: float,
    section_scale: float,
    stresses,
    start_stress: float,
    reference=None,
) -> tuple[SmoothJointConfig, np.ndarray]:
    """The micro Barton-Bandis parameters that make this joint follow the set law as a whole.

    ``law``'s k_ini and V_m are taken as the joint's macroscopic closure curve (the set law, its
    closure counted from ``start_stress``, the seated state). The contacts' own k_ini and V_m
    are chosen so that the rigid-block sum over this joint's pairs (:func:`rigid_block_closure`
    for the law's closure mode, ``reference`` the joint's reference positions: the pairs loaded
    now and those the approach brings into contact) has the set law's closure
    at ``stresses`` (Pa), in the minimax sense of the relative closure difference (Lawson's
    weighted least squares);
    ``sj_bb_kwall`` and ``sj_bb_dmax`` (per contact) stay as set. Returns the micro law and the
    relative difference its rigid-block sum leaves at each stress. A joint whose pairs tile it
    and close no gap returns the set law itself.
    """
    if not law.barton_bandis:
        raise JointlabError("calibrating a joint needs its Barton-Bandis law (sj_bb_*)")
    s = np.asarray(stresses, float)
    want = law_closure(law, s) - law_closure(law, start_stress)

    def micro(p: np.ndarray) -> SmoothJointConfig:
        return law.model_copy(
            update=dict(
                sj_bb_kini=law.sj_bb_kini * float(np.exp(p[0])),
                sj_bb_vm=law.sj_bb_vm * float(np.exp(p[1])),
            )
        )

    # The pairs, and the closures the seated ones carry (read through the set law that gave
    # them their forces), are found once; each trial law only changes what they carry.
    pairs = rigid_block_closure(world, polyline, upper, law, length, section_scale, reference)

    def residual(p: np.ndarray) -> np.ndarray:
        return pairs.with_law(micro(p)).closure(s) / want - 1.0

    p = np.zeros(2)
    r = residual(p)
    weight = np.full(s.size, 1.0 / s.size)
    for _ in range(CALIBRATION_ITERATIONS):
        jac = np.empty((s.size, 2))
        for j in range(2):
            q = p.copy()
            q[j] += CALIBRATION_STEP
            jac[:, j] = (residual(q) - r) / CALIBRATION_STEP
        root = np.sqrt(weight)[:, None]
        step = np.linalg.lstsq(root * jac, -root[:, 0] * r, rcond=None)[0]
        if micro(p + step).sj_bb_vm <= law.sj_bb_dmax:
            raise JointlabError(
                "calibrating the joint: the micro closure limit V_m would fall below sj_bb_dmax "
                f"({law.sj_bb_dmax} m); lower sj_bb_dmax or the target stress"
            )
        p = p + step
        r = residual(p)
        weight = weight * np.abs(r) + 1e-12
        weight /= weight.sum()
    return micro(p), r
