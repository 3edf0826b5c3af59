//! The smooth-joint model (Mas Ivars et al. 2011; PFC "smoothjoint", large-strain mode), with the
//! Barton-Bandis closure (Bandis, Lumsden & Barton 1983) and maximum allowed closure of the
//! improved shear box genesis study (sections 3.2 and 3.4, Tables 4-5; docs/references.md).
//! docs/models/smooth_joint.md has the equations, the derivations and what was checked against
//! the PFC manual.
//!
//! Frame: the joint's, not the pair's. n_j is the unit normal of the joint segment nearest the
//! contact point when the contact forms, fixed for the contact's life. The state stores it
//! oriented from body a's side towards body b's side (so it is the joint normal, pointing into
//! side 2, when b lies on side 2, and its negative otherwise); t_j = (-n_j.y, n_j.x).
//! Section: R = sj_rmul min(r1, r2), A = 2 R t (t = 1 m). No couple (M = 0); the force acts at the
//! contact point, so lever arms still give the discs moments, as in PFC.
//!
//! Kinematics: dU = (v_b - v_a at the contact point) dt, b relative to a. Closure increment
//! ddelta = -dU . n_j (closing positive), shear increment dU_s = dU . t_j.
//! Normal: Fn = A sigma_n(delta), compression positive, on the closure delta accumulated since
//! the discs first touched (absolute in delta, so that a closure curve is followed exactly and an
//! opened joint re-closes where it opened):
//!   linear:         sigma_n = kn delta                       (kn = sj_kn, Pa/m)
//!   Barton-Bandis:  sigma_n = k_ini delta / (1 - delta / delta_lim)        for delta <= delta_max
//!                   sigma_n = sigma_n(delta_max) + k_wall (delta - delta_max)  beyond
//! with tangent kn(delta) = k_ini / (1 - delta / delta_lim)^2 below delta_max (the improved shear
//! box genesis study, eq. of section 3.4) and the joint-wall stiffness k_wall beyond (section 3.2).
//! In tension (bonded, delta < 0) the Barton-Bandis joint uses k_ini.
//! Shear: Fs* = Fs - ks A dU_s (ks = sj_ks, Pa/m), stored as a scalar along t_j.
//! Unbonded: if Fn <= 0 the joint is open, Fn = Fs = 0. Otherwise Fs_mu = mu Fn; if |Fs*| <= Fs_mu
//! then Fs = Fs*; else slip: ds = (|Fs*| - Fs_mu) / (ks A), Fs = Fs_mu sign(Fs*) (with Fn before
//! dilation, as the PFC manual orders it and YADE JCFpm does), then the dilation closes the joint
//! by tan(psi) ds: delta += tan(psi) ds, i.e. Fn += kn(delta) A tan(psi) ds.
//! Bonded (after `World::install_bonds`): tension allowed. Tension break when -Fn/A >= sigma_c
//! (sj_ten); otherwise shear break when |Fs*| >= (c + (Fn/A) tan(phi)) A (sj_coh, sj_fa), with
//! Fn/A capped below at -sigma_c as the parallel bond does. A broken joint is unbonded from that
//! same step (tension: it opens; shear: friction applies at once) and the failure is reported.
//! Large strain: active while bonded or while the discs overlap (PFC: "bonded or gap < 0"); an
//! unbonded joint whose discs have separated forgets its forces and closure (PFC deletes it).
//!
//! Closure modes (`sj_geom`). 0, the default, is the incremental closure above (PFC's). It has an
//! artifact when two jointed blocks slide past each other: contacts are continually renewed, and
//! a pair that meets laterally while the blocks interpenetrate by D starts at delta = 0 and keeps
//! ~0 while its discs slide parallel to the joint, so it carries nothing and the blocks must sink
//! further for new contacts to take load (a cumulative contraction of about sigma / (kn phi) per
//! contact lifetime, phi the share of the joint in contact; docs/models/smooth_joint.md has the
//! lab numbers). 1 is the geometric (flat-surface) closure: the overlap of the two discs' extents
//! along n_j,
//!   delta = r_a + r_b - (x_b - x_a) . n_j + c,
//! where c is the closure the contact has added on its own: the dilation tan(psi) ds summed since
//! the discs touched (plus, for a bond installed on a pair, the offset that makes it start from its
//! current force). A pair that meets laterally at interpenetration D starts at delta = D and
//! carries its share at once: the blocks behave as two surfaces, with no history to ratchet.
//! In geometric mode:
//! - the closure depends on the centres only (a disc's extent does not change when it spins), so
//!   the normal force acts through the centres (`LawOutput::f_central`, no lever arm): the normal
//!   force is then minus the gradient of A e(delta(x_a, x_b)), exactly conservative. Applied at the
//!   contact point, its lever arm would give the discs moments whose work no closure change
//!   matches: a constant torque that spins a free disc up without bound. The price: the pair's two
//!   normal forces are not collinear (offset by the lateral offset s = (x_b - x_a) . t_j), so each
//!   pair exerts a couple Fn s on the pair; pairs meet at -s and leave at +s, so it averages out
//!   over a sliding joint. Shear stays incremental at the contact point, as in mode 0 (its
//!   increment includes the rotations, so its spring energy is consistent with its moments).
//! - activity: an unbonded contact is active while delta > 0 and the discs overlap. Overlapping
//!   discs always have r_a + r_b - (x_b - x_a) . n_j >= r_a + r_b - d > 0, so this is the disc
//!   overlap (PFC's large-strain rule) and no lateral-projection criterion is used: a pair at
//!   normal separation h = r_a + r_b - D engages over a lateral window |s| < sqrt((r_a + r_b)^2 -
//!   h^2) ~ sqrt(2 (r_a + r_b) D), so the share in contact grows as the joint closes (a stiffening,
//!   not a ratchet). A lateral-projection rule (|s| < R_a + R_b) would make pairs act well beyond
//!   touching, where the broad phase does not list them (Verlet margin 0.2 r_min) and the force
//!   pass sends unbonded non-overlapping pairs to `open`.
//! - the creation ramp: an unbonded pair stores the energy A W(u) e(delta), u = s / g with s =
//!   r_a + r_b - d the discs' own overlap and g = r_a + r_b - (x_b - x_a) . n_j, W(u) = u^2 (3 -
//!   2u) below u = 1, 1 beyond (see `RAMP_STIFFNESS`). u is 0 where the discs touch and part and
//!   1 at the centre of the lateral window, so the force is continuous at creation and loss
//!   (without it a pair entered with A sigma_n(D) and A e(D) that no work paid for, and a resting
//!   packing chattered at the window edges). The force, minus the gradient of that potential, is
//!   A [W sigma - e W' s / g^2] n_j + A [e W' / g] n through the centres: still exactly
//!   conservative (W is stored to 1/65535 for the energy books and used so in the force too).
//! - bonded: tension while delta < 0 and the break rules are unchanged; `install_bonds` resets the
//!   geometric reference, so a bond starts from its current force as in mode 0.
//! - particle-wall contacts cannot use it (a wall has no extent along n_j): `World::add_wall`
//!   rejects such a law.
//! - a cut specimen is no place for it: discs straddle the joint line, so side-by-side pairs across
//!   it would start with closures of about a diameter (the Python config rejects the pairing).
//!
//! Mobilised start (`sj_mob = 1`; off by default, and then nothing below runs). A pair that starts
//! to carry load starts with no shear force and needs mu sigma / ks of slip to reach its friction
//! limit; when that is longer than a pair lives (its lateral window, ~sqrt(2 (r_a + r_b) D) in
//! geometric mode), a sliding joint's contacts part before they are mobilised and the joint slides
//! below mu sigma_n (docs/shear.md, "Known limits"). With the option, a pair in the entry half of
//! its window keeps at least the joint's mean mobilisation m times its friction limit:
//!   Fs >= m mu Fn (along sign(m)),  m = sum(Fs) / sum(mu Fn), clipped to [-1, 1],
//! summed over the law's loaded unbonded contacts at the previous force pass (`world/mobilisation.rs`;
//! Fs is the force on the side-2 body along the joint's own tangent whichever body is a, so the
//! sum needs no sign fix). The entry half: the pair's lateral offset (x_b - x_a) . t_j has the
//! sign of m, i.e. the joint's slip (which Fs resists) carries the pair towards the centre of its
//! window, where its share of the joint (its normal force) grows. A start value alone, m mu Fn at
//! the first loaded pass, would do nothing: the normal force starts at 0 (the creation ramp, or
//! the closure from 0 in incremental mode). Why: the joint's shear displacement is the joint's,
//! not the pair's; on a continuous surface the area a pair takes over carries the joint's stress
//! ratio. A joint at rest (m ~ 0) behaves as without the option; a sliding joint (m -> 1) makes
//! its contacts at the limit. Only entry-half pairs are raised, so at rest the raised half is
//! averaged with the other and m cannot ratchet away from the contacts' own state (raising every
//! pair for its whole life did: measured, a 7 MPa planar joint ran away to m = -1). The
//! shear spring energy the floor adds is work no force did: each pass returns it
//! (`LawOutput::supplied`) and the energy books carry it as an input. Particle-particle contacts
//! only (`World::add_wall` refuses such a law: a wall contact has no lateral window).

use serde::{Deserialize, Serialize};

use crate::contact::interface::{
    read_params, ContactLaw, CrackMode, FailureInfo, Geometry, LawOutput, Pair,
};
use crate::error::{Error, Result};

const LAW: &str = "smooth_joint";

/// How the joint's normal stress depends on its closure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Closure {
    /// sigma_n = kn delta (kn in Pa/m).
    Linear { kn: f64 },
    /// Barton-Bandis hyperbola up to the maximum allowed closure, joint-wall stiffness beyond.
    BartonBandis {
        /// Initial normal stiffness k_ini (Pa/m).
        kini: f64,
        /// Closure limit delta_lim of the hyperbola (m), Bandis' V_m.
        vm: f64,
        /// Joint-wall compression stiffness beyond delta_max (Pa/m).
        kwall: f64,
        /// Maximum allowed closure delta_max < delta_lim (m).
        dmax: f64,
    },
}

impl Closure {
    /// Normal stress (Pa, compression positive) at closure `d` (m).
    #[inline]
    pub fn stress(&self, d: f64) -> f64 {
        match *self {
            Closure::Linear { kn } => kn * d,
            Closure::BartonBandis {
                kini,
                vm,
                kwall,
                dmax,
            } => {
                if d <= 0.0 {
                    kini * d
                } else if d <= dmax {
                    kini * d / (1.0 - d / vm)
                } else {
                    kini * dmax / (1.0 - dmax / vm) + kwall * (d - dmax)
                }
            }
        }
    }

    /// The stiffest tangent the closure can reach (Pa/m): what the time step must allow for,
    /// since a closure stiffens between the rebuilds that re-evaluate the step.
    pub fn max_tangent(&self) -> f64 {
        match *self {
            Closure::Linear { kn } => kn,
            Closure::BartonBandis {
                kini,
                vm,
                kwall,
                dmax,
            } => (kini / (1.0 - dmax / vm).powi(2)).max(kwall),
        }
    }

    /// Elastic energy per unit area stored at closure `d` (J/m^2): the integral of sigma_n.
    fn energy(&self, d: f64) -> f64 {
        match *self {
            Closure::Linear { kn } => 0.5 * kn * d * d,
            Closure::BartonBandis {
                kini,
                vm,
                kwall,
                dmax,
            } => {
                // Integral of kini x / (1 - x / vm) dx = kini vm^2 (-u - ln(1 - u)), u = x / vm.
                let hyp = |x: f64| {
                    let u = x / vm;
                    kini * vm * vm * (-u - (-u).ln_1p())
                };
                if d <= 0.0 {
                    0.5 * kini * d * d
                } else if d <= dmax {
                    hyp(d)
                } else {
                    let e = d - dmax;
                    hyp(dmax) + self.stress(dmax) * e + 0.5 * kwall * e * e
                }
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SmoothJointLaw {
    pub closure: Closure,
    /// Shear stiffness per area ks (Pa/m); PFC's default 0.
    pub sj_ks: f64,
    /// Friction coefficient mu (>= 0).
    pub sj_fric: f64,
    /// Dilation angle psi (degrees, [0, 90)).
    pub sj_da: f64,
    /// Radius multiplier lambda > 0; PFC's default 1 makes the joint section as wide as the
    /// smaller disc.
    pub sj_rmul: f64,
    /// Bonded strengths: tensile strength sigma_c and cohesion c (Pa), friction angle phi (deg).
    pub sj_ten: f64,
    pub sj_coh: f64,
    pub sj_fa: f64,
    /// Geometric (flat-surface) closure (`sj_geom = 1`) instead of the incremental one.
    #[serde(default)]
    pub geometric: bool,
    /// Mobilised start (`sj_mob = 1`): entry-half pairs keep at least the mean mobilisation.
    #[serde(default)]
    pub mobilised: bool,
    /// The law's mean mobilisation m in [-1, 1] at the last force pass (state, not a parameter:
    /// `World::update_mobilisation` sets it after each pass, and it is checkpointed with the law).
    #[serde(default)]
    pub mob: f64,
    tan_psi: f64,
    tan_phi: f64,
}

/// Per-contact state, 48 bytes, boxed in `ContactState` (so the enum stays at the parallel
/// bond's 40 plus its tag): the joint normal in f32 (a direction fixed at creation; 1e-7 is far
/// below any geometric tolerance of a packing), the bond flag, and the geometric mode's closure
/// reference, ramp share and force across.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SmoothJointState {
    /// Accumulated closure delta (m), closing positive; < 0 only while bonded (tension).
    pub delta: f64,
    /// Shear force along t_j (N per metre, the force on b).
    pub fs: f64,
    /// Section area A = 2 R t (m^2 per metre).
    pub area: f64,
    /// Joint normal, oriented from a's side into b's side.
    pub nj: [f32; 2],
    pub bonded: bool,
    /// Geometric mode: the part of `delta` that is the discs' extent overlap r_a + r_b - (x_b -
    /// x_a) . n_j at the last force pass, rounded to f32 and used as rounded (so that the rest,
    /// delta - geo, is recovered exactly each step; 6e-8 of the closure is far below anything
    /// physical). 0 in incremental mode.
    #[serde(default)]
    pub geo: f32,
    /// Geometric mode: 1 - W, the share the creation ramp withholds at the last force pass, as a
    /// fraction of 65535 (0: full force; always 0 in incremental mode and while bonded). Kept so
    /// that the strain energy and the reported normal force carry the ramp (1.5e-5 resolution).
    #[serde(default)]
    pub ramp_cut: u16,
    /// Geometric mode, unbonded, on the creation ramp at the last force pass: the force the pair
    /// exerts across the joint, F . n_j through the centres (the ramp's own term included), which
    /// the Coulomb limit is taken from and which is reported as the normal force. Off the ramp
    /// (and always in incremental mode) false and 0: the normal force is A sigma_n(delta).
    #[serde(default)]
    pub on_ramp: bool,
    #[serde(default)]
    pub fn_across: f64,
}

impl SmoothJointState {
    pub fn normal(&self) -> [f64; 2] {
        [self.nj[0] as f64, self.nj[1] as f64]
    }
}

pub const PARAMS: &[&str] = &[
    "sj_kn",
    "sj_ks",
    "sj_fric",
    "sj_da",
    "sj_rmul",
    "sj_ten",
    "sj_coh",
    "sj_fa",
    "sj_bb_kini",
    "sj_bb_vm",
    "sj_bb_kwall",
    "sj_bb_dmax",
    "sj_geom",
    "sj_mob",
];

impl SmoothJointLaw {
    pub fn from_params(params: &[(String, f64)]) -> Result<Self> {
        let mut slots: Vec<Option<f64>> = vec![None; PARAMS.len()];
        {
            let mut spec: Vec<(&str, &mut Option<f64>)> =
                PARAMS.iter().copied().zip(slots.iter_mut()).collect();
            read_params(LAW, params, &mut spec)?;
        }
        let get = |name: &str| slots[PARAMS.iter().position(|n| *n == name).unwrap_or(0)];
        let bb = ["sj_bb_kini", "sj_bb_vm", "sj_bb_kwall", "sj_bb_dmax"].map(get);
        let closure = match (get("sj_kn"), bb) {
            (Some(kn), [None, None, None, None]) => Closure::Linear { kn },
            (None, [Some(kini), Some(vm), Some(kwall), Some(dmax)]) => Closure::BartonBandis {
                kini,
                vm,
                kwall,
                dmax,
            },
            (None, [None, None, None, None]) => {
                return Err(Error::invalid(
                    format!("{LAW}.sj_kn"),
                    "is required (normal stiffness per area, Pa/m), or give the Barton-Bandis \
                     closure sj_bb_kini, sj_bb_vm, sj_bb_kwall, sj_bb_dmax",
                ))
            }
            _ => {
                return Err(Error::invalid(
                    LAW,
                    "give either sj_kn or all four of sj_bb_kini, sj_bb_vm, sj_bb_kwall, \
                     sj_bb_dmax (Barton-Bandis closure), not a mix",
                ))
            }
        };
        let law = SmoothJointLaw::new(
            closure,
            get("sj_ks").unwrap_or(0.0),
            get("sj_fric").unwrap_or(0.0),
            get("sj_da").unwrap_or(0.0),
            get("sj_rmul").unwrap_or(1.0),
            [
                get("sj_ten").unwrap_or(0.0),
                get("sj_coh").unwrap_or(0.0),
                get("sj_fa").unwrap_or(0.0),
            ],
        );
        let law = SmoothJointLaw {
            geometric: match get("sj_geom") {
                None => false,
                Some(0.0) => false,
                Some(1.0) => true,
                Some(m) => {
                    return Err(Error::invalid(
                        format!("{LAW}.sj_geom"),
                        format!(
                            "{m} must be 0 (incremental closure) or 1 (geometric closure: the \
                             discs' extent overlap along the joint normal)"
                        ),
                    ))
                }
            },
            mobilised: match get("sj_mob") {
                None | Some(0.0) => false,
                Some(1.0) => true,
                Some(m) => {
                    return Err(Error::invalid(
                        format!("{LAW}.sj_mob"),
                        format!(
                            "{m} must be 0 (new contacts start with no shear force) or 1 (new \
                             contacts take the joint's mean mobilisation)"
                        ),
                    ))
                }
            },
            ..law
        };
        law.validate()?;
        Ok(law)
    }

    /// A law from its parameters (not validated: call [`SmoothJointLaw::validate`]).
    /// `strength` is [sj_ten, sj_coh, sj_fa].
    pub fn new(
        closure: Closure,
        sj_ks: f64,
        sj_fric: f64,
        sj_da: f64,
        sj_rmul: f64,
        strength: [f64; 3],
    ) -> Self {
        SmoothJointLaw {
            closure,
            sj_ks,
            sj_fric,
            sj_da,
            sj_rmul,
            sj_ten: strength[0],
            sj_coh: strength[1],
            sj_fa: strength[2],
            geometric: false,
            mobilised: false,
            mob: 0.0,
            tan_psi: sj_da.to_radians().tan(),
            tan_phi: strength[2].to_radians().tan(),
        }
    }

    pub fn validate(&self) -> Result<()> {
        let check = |f: &str, v: f64, ok: bool, want: &str| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err(Error::invalid(
                    format!("{LAW}.{f}"),
                    format!("{v} must be {want}"),
                ))
            }
        };
        match self.closure {
            Closure::Linear { kn } => check("sj_kn", kn, kn > 0.0, "> 0 (Pa/m)")?,
            Closure::BartonBandis {
                kini,
                vm,
                kwall,
                dmax,
            } => {
                check("sj_bb_kini", kini, kini > 0.0, "> 0 (Pa/m)")?;
                check("sj_bb_vm", vm, vm > 0.0, "> 0 (m)")?;
                check("sj_bb_kwall", kwall, kwall > 0.0, "> 0 (Pa/m)")?;
                let want = format!("in (0, sj_bb_vm = {vm}) (m): the hyperbola diverges at vm");
                check("sj_bb_dmax", dmax, dmax > 0.0 && dmax < vm, &want)?;
            }
        }
        check("sj_ks", self.sj_ks, self.sj_ks >= 0.0, ">= 0 (Pa/m)")?;
        check("sj_fric", self.sj_fric, self.sj_fric >= 0.0, ">= 0")?;
        let (da, fa) = (self.sj_da, self.sj_fa);
        check("sj_da", da, (0.0..90.0).contains(&da), "in [0, 90) degrees")?;
        check("sj_fa", fa, (0.0..90.0).contains(&fa), "in [0, 90) degrees")?;
        check("sj_rmul", self.sj_rmul, self.sj_rmul > 0.0, "> 0")?;
        check("sj_ten", self.sj_ten, self.sj_ten >= 0.0, ">= 0 (Pa)")?;
        check("sj_coh", self.sj_coh, self.sj_coh >= 0.0, ">= 0 (Pa)")?;
        if self.mobilised && self.sj_ks <= 0.0 {
            return Err(Error::invalid(
                format!("{LAW}.sj_mob"),
                "needs sj_ks > 0: the mobilised shear force is held by the shear spring",
            ));
        }
        Ok(())
    }

    /// The state of a new contact whose joint normal, oriented from a's side into b's, is `nj`,
    /// with `scale` times the law's section 2 lambda min(r1, r2) (the joint's section factor,
    /// 1 unless `World::normalize_joint_sections` set it).
    pub fn new_joint_state(&self, pair: Pair, nj: [f64; 2], scale: f64) -> SmoothJointState {
        let r = match pair {
            Pair::Particles { ra, rb } => ra.min(rb),
            Pair::Wall { r } => r,
        };
        SmoothJointState {
            delta: 0.0,
            fs: 0.0,
            area: scale * 2.0 * self.sj_rmul * r,
            nj: [nj[0] as f32, nj[1] as f32],
            bonded: false,
            geo: 0.0,
            ramp_cut: 0,
            on_ramp: false,
            fn_across: 0.0,
        }
    }

    /// Geometric mode: make a bond installed now start from the contact's current force, whatever
    /// the discs' extent overlap (`dx`, `dy`: x_b - x_a). The closure is kept and the geometric
    /// reference moved to the present positions, so only later motion changes the force (a
    /// separated pair, whose closure was reset to 0, starts unloaded as in incremental mode).
    pub fn rebase_for_bond(&self, s: &mut SmoothJointState, ra: f64, rb: f64, dx: f64, dy: f64) {
        if self.geometric {
            let n = s.normal();
            s.geo = (ra + rb - (dx * n[0] + dy * n[1])) as f32;
            s.ramp_cut = 0;
            s.on_ramp = false;
            s.fn_across = 0.0;
        }
    }

    /// The force on b: normal `fn_` along n_j and shear `fs` along t_j. In geometric mode the
    /// normal part acts through the centres (see the module doc); the sums are written out so the
    /// incremental mode's arithmetic is what it always was.
    #[inline]
    fn set_force(&self, out: &mut LawOutput, fn_: f64, fs: f64, n: [f64; 2], t: [f64; 2]) {
        if self.geometric {
            out.f = [fs * t[0], fs * t[1]];
            out.f_central = [fn_ * n[0], fn_ * n[1]];
        } else {
            out.f = [fn_ * n[0] + fs * t[0], fn_ * n[1] + fs * t[1]];
        }
    }

    /// Normal force (compression positive) of a state: A sigma_n(delta); in geometric mode, for a
    /// pair on its creation ramp, the force across the joint the last force pass applied and
    /// took the Coulomb limit from (`fn_across`, the ramp's own term included).
    #[inline]
    pub fn normal_force(&self, s: &SmoothJointState) -> f64 {
        if s.on_ramp {
            return s.fn_across;
        }
        if !s.bonded && s.delta <= 0.0 {
            return 0.0;
        }
        ramp_kept(s) * self.closure.stress(s.delta) * s.area
    }

    /// Geometric mode, unbonded, inside the ramp (W < 1): the force on b through the centres,
    /// minus the gradient of U = A W(u) e(delta) with u = s / g (see `RAMP_STIFFNESS`):
    ///   F_b = A [W sigma - e W' s / g^2] n_j + A [e W' / g] n
    /// (d delta / d x_b = d g / d x_b = -n_j, d s / d x_b = -n; the contact's own closure c is a
    /// constant), as its two coefficients (along n_j, along n), and the force across the joint
    /// F_b . n_j. `ext` is g, unrounded.
    #[inline]
    fn ramped(&self, s: &SmoothJointState, r: Ramp, g: &Geometry, ext: f64) -> (f64, f64, f64) {
        let n = s.normal();
        let (sigma, e) = (self.closure.stress(s.delta), self.closure.energy(s.delta));
        let along_nj = s.area * (r.w * sigma - e * r.dw * g.overlap / (ext * ext));
        let along_n = s.area * e * r.dw / ext;
        let across = along_nj + along_n * (g.n[0] * n[0] + g.n[1] * n[1]);
        (along_nj, along_n, across)
    }

    /// The ramped force of `ramped` on b, and the shear force along t_j.
    #[inline]
    fn set_ramped_force(
        &self,
        out: &mut LawOutput,
        s: &SmoothJointState,
        c: (f64, f64),
        g: &Geometry,
    ) {
        let n = s.normal();
        let t = [-n[1], n[0]];
        let (along_nj, along_n) = c;
        out.f = [s.fs * t[0], s.fs * t[1]];
        out.f_central = [
            along_nj * n[0] + along_n * g.n[0],
            along_nj * n[1] + along_n * g.n[1],
        ];
    }

    /// On the step a bond broke, the energy released: what the bonded state held (plus what the
    /// mobilised start supplied), less what the unbonded state keeps and what this step booked as
    /// friction.
    #[inline]
    fn book_release(&self, out: &mut LawOutput, held: Option<f64>, s: &SmoothJointState) {
        if let (Some(e0), Some(f)) = (held, out.failed.as_mut()) {
            f.energy = (e0 + out.supplied - self.strain_energy(s) - out.friction).max(0.0);
        }
    }

    /// Mobilised start (module doc): the trial shear force, raised to the floor m mu Fn along
    /// sign(m) while the pair is in the entry half of its lateral window for the joint's slip
    /// direction; the spring energy the raise adds goes to `out.supplied`. `fn_` is this pass's
    /// normal force before slip.
    #[inline]
    fn mobilise(
        &self,
        s: &SmoothJointState,
        g: &Geometry,
        fs_trial: f64,
        fn_: f64,
        out: &mut LawOutput,
    ) -> f64 {
        let n = s.normal();
        // The lateral offset of b from a along t_j, (x_b - x_a) . t_j with x_b - x_a = d n. Fs > 0
        // resists b sliding along -t_j relative to a, so with m > 0 the pair is still
        // approaching the centre of its window (its share of the joint growing) while the
        // offset is > 0; the mirror image for m < 0.
        let lateral = (g.ra + g.rb - g.overlap) * (g.n[1] * n[0] - g.n[0] * n[1]);
        let floor = self.mob * self.sj_fric * fn_;
        let fs = if lateral * self.mob <= 0.0 {
            fs_trial
        } else if self.mob > 0.0 {
            fs_trial.max(floor)
        } else {
            fs_trial.min(floor)
        };
        // validate() makes sj_ks > 0 when the option is on.
        out.supplied = (fs * fs - fs_trial * fs_trial) / (2.0 * self.sj_ks * s.area);
        fs
    }

    /// Bond failure under trial forces (fn_, fs_trial); None while it holds.
    #[inline]
    fn failure(&self, s: &SmoothJointState, fn_: f64, fs_trial: f64) -> Option<FailureInfo> {
        let sigma = fn_ / s.area; // compression positive
        let tau = fs_trial.abs() / s.area;
        // The `> 0` guards keep a bond of zero strength intact until it is actually loaded.
        let mode = if -sigma > 0.0 && -sigma >= self.sj_ten {
            CrackMode::Tension
        } else if tau > 0.0 && tau >= self.sj_coh + sigma.max(-self.sj_ten) * self.tan_phi {
            CrackMode::Shear
        } else {
            return None;
        };
        Some(FailureInfo {
            mode,
            normal_stress: sigma,
            shear_stress: tau,
            width: s.area, // 2R with t = 1 m
            // Filled in by `force` once the unbonded rule has run (see there).
            energy: 0.0,
        })
    }
}

/// Geometric mode, the creation ramp: an unbonded pair carries the share W(u) of its closure's
/// energy, U = A W(u) e(delta), u = s / g with s = r_a + r_b - d the discs' own overlap and g =
/// r_a + r_b - (x_b - x_a) . n_j their extent overlap (s <= g while they overlap; s = g when
/// aligned along n_j). W(u) = u^2 (3 - 2 u) on [0, 1] (smoothstep: W and W' vanish at u = 0, W' at
/// u = 1, so the force, which involves W', is continuous at both ends; W = 1 for u >= 1). For a
/// pair at lateral offset l in its window |l| < l_max, u = 1 - (l / l_max)^2 to leading order, so
/// u measures where in its window a pair sits, independent of the closure's scale: 0 at the edge
/// where the discs touch and part, 1 at the centre. With c = 0 the force along n_j is then
/// A sigma_n (1 - (1 - u)^3) to leading order (n ~ n_j): monotonic from 0 to the full share, no
/// overshoot (a ramp narrower than the window would overshoot it: the work W e must be supplied
/// over the ramp). The price, a stiffness: the largest eigenvalue of the Hessian of U is
/// 3 k A (delta / g)^2 (from A e W'' / g^2 with e <= k delta^2 / 2 and W'' <= 6; measured
/// numerically 2.995 kn A for a linear closure with c = 0, 11.96 with c = g), which the time step
/// allows for.
const RAMP_STIFFNESS: f64 = 3.0;

/// The creation ramp at a pair's overlap `s` and extent overlap `g` (> 0): the factor W as the
/// state stores it (1 - cut / 65535, so that the force, the Coulomb limit, the reported normal
/// force and the strain energy all use the same W), dW/du unrounded, and whether the pair is on
/// the ramp (u < 1; W' may be nonzero there while W rounds to 1).
#[derive(Clone, Copy)]
struct Ramp {
    on: bool,
    w: f64,
    dw: f64,
    cut: u16,
}

/// Off the ramp: the full force (and always in incremental mode).
const FULL: Ramp = Ramp {
    on: false,
    w: 1.0,
    dw: 0.0,
    cut: 0,
};

#[inline]
fn ramp(s: f64, g: f64) -> Ramp {
    let u = s / g;
    if u >= 1.0 {
        return FULL;
    }
    let (w, dw) = if u <= 0.0 {
        (0.0, 0.0)
    } else {
        (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u))
    };
    let cut = ((1.0 - w) * u16::MAX as f64).round() as u16;
    Ramp {
        on: true,
        w: 1.0 - cut as f64 / u16::MAX as f64,
        dw,
        cut,
    }
}

/// The share W the state's last force pass kept (1 outside the ramp and in incremental mode).
#[inline]
fn ramp_kept(s: &SmoothJointState) -> f64 {
    if s.ramp_cut == 0 {
        1.0
    } else {
        1.0 - s.ramp_cut as f64 / u16::MAX as f64
    }
}

/// The overlap of the two discs' extents along the joint normal `nj`: r_a + r_b - (x_b - x_a).nj,
/// with x_b - x_a = d n and d = r_a + r_b - overlap.
#[inline]
fn extent_overlap(g: &Geometry, nj: [f64; 2]) -> f64 {
    let sum = g.ra + g.rb;
    sum - (sum - g.overlap) * (g.n[0] * nj[0] + g.n[1] * nj[1])
}

impl ContactLaw for SmoothJointLaw {
    type State = SmoothJointState;

    /// A state with the joint normal along +y: only for stiffness estimates; the assignment rule
    /// creates real contacts with [`SmoothJointLaw::new_joint_state`].
    fn new_state(&self, pair: Pair) -> SmoothJointState {
        self.new_joint_state(pair, [0.0, 1.0], 1.0)
    }

    #[inline]
    fn force(&self, g: &Geometry, s: &mut SmoothJointState) -> LawOutput {
        let n = s.normal();
        let t = [-n[1], n[0]];
        let du = [g.dv[0] * g.dt, g.dv[1] * g.dt];
        let mut ext = 0.0;
        if self.geometric {
            // The closure the contact added on its own (dilation, bond offset) carries over; the
            // extent overlap is recomputed from the centres.
            let own = s.delta - s.geo as f64;
            ext = extent_overlap(g, n);
            s.geo = ext as f32;
            s.delta = s.geo as f64 + own;
        } else {
            s.delta -= du[0] * n[0] + du[1] * n[1];
        }
        let ks_a = self.sj_ks * s.area;
        let fs_trial = s.fs - ks_a * (du[0] * t[0] + du[1] * t[1]);
        let mut out = LawOutput::default();
        // Elastic energy of the bonded state this step would have had: what a break releases,
        // less what the unbonded rule keeps or books as friction (filled in below).
        let mut held = None;
        if s.bonded {
            let fn_ = self.closure.stress(s.delta) * s.area;
            match self.failure(s, fn_, fs_trial) {
                None => {
                    s.fs = fs_trial;
                    self.set_force(&mut out, fn_, s.fs, n, t);
                    return out;
                }
                Some(f) => {
                    let trial = SmoothJointState {
                        fs: fs_trial,
                        ..s.clone()
                    };
                    held = Some(self.strain_energy(&trial));
                    // Unbonded from this step on; the friction rule below takes the trial force.
                    s.bonded = false;
                    out.failed = Some(f);
                }
            }
        }
        if s.delta <= 0.0 {
            // Open joint: no force, and no shear memory when it closes again.
            s.fs = 0.0;
            s.on_ramp = false;
            s.fn_across = 0.0;
            self.book_release(&mut out, held, s);
            return out;
        }
        // Geometric mode: the creation ramp (W = 1 but in the outer part of the lateral window).
        let r = if self.geometric {
            ramp(g.overlap, ext)
        } else {
            FULL
        };
        // On the ramp the pair presses across the joint with more than W A sigma_n (the ramp's
        // own term, the gradient of W): friction is limited by that actual force.
        let fn_before = if r.on {
            self.ramped(s, r, g, ext).2
        } else {
            self.closure.stress(s.delta) * s.area
        };
        let limit = self.sj_fric * fn_before;
        let fs_trial = if self.mobilised {
            self.mobilise(s, g, fs_trial, fn_before, &mut out)
        } else {
            fs_trial
        };
        if fs_trial.abs() > limit {
            s.fs = limit.copysign(fs_trial);
            if ks_a > 0.0 {
                let slip = (fs_trial.abs() - limit) / ks_a;
                out.friction = limit * slip;
                s.delta += self.tan_psi * slip;
            }
        } else {
            s.fs = fs_trial;
        }
        if r.on {
            s.ramp_cut = r.cut;
            let (along_nj, along_n, across) = self.ramped(s, r, g, ext);
            s.on_ramp = true;
            s.fn_across = across;
            self.set_ramped_force(&mut out, s, (along_nj, along_n), g);
        } else {
            s.ramp_cut = 0;
            s.on_ramp = false;
            s.fn_across = 0.0;
            let fn_ = self.closure.stress(s.delta) * s.area;
            self.set_force(&mut out, fn_, s.fs, n, t);
        }
        self.book_release(&mut out, held, s);
        out
    }

    #[inline]
    fn central_forces(&self) -> bool {
        self.geometric
    }

    #[inline]
    fn open(&self, s: &mut SmoothJointState) {
        // Only reached for an unbonded joint whose discs have separated (large-strain mode).
        s.delta = 0.0;
        s.fs = 0.0;
        s.geo = 0.0;
        s.ramp_cut = 0;
        s.on_ramp = false;
        s.fn_across = 0.0;
    }

    #[inline]
    fn stiffness(&self, s: &SmoothJointState) -> (f64, f64) {
        let ks = self.sj_ks * s.area;
        if self.geometric && !s.bonded {
            // Any unbonded geometric contact may enter its creation ramp before the next rebuild;
            // its stiffness there is 3 k A (delta / g)^2 (at least the closure's own k A).
            let g = s.geo as f64;
            let ratio = if g > 0.0 { (s.delta / g).max(1.0) } else { 1.0 };
            let k = RAMP_STIFFNESS * ratio * ratio * self.closure.max_tangent();
            return (k * s.area + ks, ks);
        }
        (self.closure.max_tangent() * s.area + ks, ks)
    }

    #[inline]
    fn allows_overlap(&self) -> bool {
        true // discs on the two sides of a joint slide past and through each other
    }

    fn persistent(&self, s: &SmoothJointState) -> bool {
        s.bonded
    }

    fn strain_energy(&self, s: &SmoothJointState) -> f64 {
        if !s.bonded && s.delta <= 0.0 {
            return 0.0;
        }
        let mut e = ramp_kept(s) * self.closure.energy(s.delta) * s.area;
        if self.sj_ks > 0.0 {
            e += 0.5 * s.fs * s.fs / (self.sj_ks * s.area);
        }
        e
    }

    #[inline]
    fn active(&self, s: &SmoothJointState) -> bool {
        s.bonded || s.delta > 0.0
    }

    fn normal_shear(&self, s: &SmoothJointState) -> (f64, f64) {
        (self.normal_force(s), s.fs)
    }
}
