"""What a closure test of a discrete smooth joint should measure (issue 5, item 5).

Each contact across the joint carries Fn = A sigma_j(delta) (MODELS.md section 3): A = 2 s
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
- pairs at a gap D_i > 0 come into contact as the joint closes (closures of a few tenths of a
  disc radius are what paper 002's parameters give), which stiffens the curve further.

Only where the sections tile the joint (phi = 1, e.g. two aligned rows of equal discs) and no
pair closes a gap does the curve equal the set law. :class:`RigidBlockClosure` evaluates the
sum for a specimen from the positions and forces at the start of loading; the blocks' own
deformation is what the closure gauge (:mod:`jointlab.lab.joint_gauge`) removes.
"""

from __future__ import annotations

import numpy as np

from jointlab.errors import JointlabError
from jointlab.specimen.joint_config import SmoothJointConfig
from jointlab.theory.bandis import capped_closure_from_stress, capped_closure_stress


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


def _vertical_normal(polyline: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Vertical component of the unit joint normal of the polyline segment over each x."""
    p = np.asarray(polyline, float)
    seg = np.clip(np.searchsorted(p[:, 0], x) - 1, 0, len(p) - 2)
    d = p[seg + 1] - p[seg]
    return np.abs(d[:, 0]) / np.hypot(d[:, 0], d[:, 1])


class RigidBlockClosure:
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
        if length <= 0:
            raise JointlabError(f"joint length must be > 0, got {length}")
        self.law, self.length = law, float(length)
        pos, r = world.positions, world.radii
        up = np.asarray(upper, bool)
        poly = np.asarray(polyline, float)
        h = pos[:, 1] - np.interp(pos[:, 0], poly[:, 0], poly[:, 1])
        # Pairs the approach can reach: within two largest diameters plus the largest closure
        # the law allows before its wall (or ten times the mean disc for a linear joint).
        reach = law.sj_bb_vm if law.barton_bandis else 10 * float(r.mean())
        near = np.abs(h) <= 4 * float(r.max()) + reach
        lo = np.nonzero(near & ~up)[0]
        hi = np.nonzero(near & up)[0]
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

    def closure(self, stress) -> np.ndarray:
        """Block approach (m) at platen ``stress`` (Pa): the inverse of :meth:`stress`
        (bisection; the sum rises monotonically once any pair is loaded)."""
        s = np.atleast_1d(np.asarray(stress, float))
        lo = np.full(s.shape, float(min(self.d_form.min(initial=0.0), 0.0)) - 1e-9)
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
