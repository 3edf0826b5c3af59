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
//! The law is split by concern: the closure curves and the geometric closure (`closure.rs`), the
//! geometric mode's creation ramp (`ramp.rs`), the mobilised start (`mobilised.rs`), and the force
//! update with its bond failure and energy bookkeeping (`force.rs`), and what the world asks of
//! the law beyond one contact (`hooks.rs`); this file holds the law's parameters and state.

mod closure;
mod force;
mod hooks;
mod mobilised;
mod ramp;
#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

use crate::contact::interface::Pair;
use crate::contact::params::{check_angle, LawParams, Param};
use crate::error::{Error, Result};
pub use closure::Closure;

const LAW: &str = "smooth_joint";

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SmoothJointLaw {
    pub closure: Closure,
    /// Shear stiffness per area ks (Pa/m); PFC's default 0.
    pub sj_ks: f64,
    /// Friction coefficient mu (>= 0).
    pub sj_fric: f64,
    /// Dilation angle psi (rad, [0, pi/2); PFC takes degrees).
    pub sj_da: f64,
    /// Radius multiplier lambda > 0; PFC's default 1 makes the joint section as wide as the
    /// smaller disc.
    pub sj_rmul: f64,
    /// Bonded strengths: tensile strength sigma_c and cohesion c (Pa), friction angle phi (rad).
    pub sj_ten: f64,
    pub sj_coh: f64,
    pub sj_fa: f64,
    /// Geometric (flat-surface) closure (`sj_geom = true`) instead of the incremental one.
    #[serde(default)]
    pub geometric: bool,
    /// Mobilised start (`sj_mob = true`): entry-half pairs keep at least the mean mobilisation.
    #[serde(default)]
    pub mobilised: bool,
    /// The law's mean mobilisation m in [-1, 1] at the last force pass (state, not a parameter:
    /// its `after_force_pass` hook sets it after each pass, and it is checkpointed with the law).
    #[serde(default)]
    pub mob: f64,
    tan_psi: f64,
    tan_phi: f64,
}

/// Per-contact state, 56 bytes, boxed in `ContactState` (so the enum stays at the parallel
/// bond's 40 plus its tag): the joint normal in f32 (a direction fixed at creation; 1e-7 is far
/// below any geometric tolerance of a packing), the bond flag, and the geometric mode's closure
/// reference, ramp share, force across and reference offset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// Geometric mode: the pair's extent overlap at its joint's reference positions, which its
    /// closure does not count (`crate::joints`, "Reference"; 0 without a reference). Fixed for the
    /// contact's life, so that a pair that parts and meets again within the neighbour list
    /// starts again from it (f32: 6e-8 of an overlap below a diameter). A bond installed on
    /// the pair moves it, so that the bond starts from the contact's current force, and moves
    /// `ref_lateral` to its place then.
    #[serde(default)]
    pub offset: f32,
    /// Geometric mode: the pair's lateral separation (x_b - x_a) . t_j at its joint's reference
    /// (NaN: no reference, the closure's own part is carried from step to step). With it the
    /// closure is recomputed each step as the extent overlap - offset + the dilation tan(psi)
    /// times the joint's slip at the pair (`force.rs`, "reference dilation").
    #[serde(default = "no_reference")]
    pub ref_lateral: f32,
}

fn no_reference() -> f32 {
    f32::NAN
}

impl Default for SmoothJointState {
    fn default() -> Self {
        SmoothJointState {
            delta: 0.0,
            fs: 0.0,
            area: 0.0,
            nj: [0.0, 0.0],
            bonded: false,
            geo: 0.0,
            ramp_cut: 0,
            on_ramp: false,
            fn_across: 0.0,
            offset: 0.0,
            ref_lateral: no_reference(),
        }
    }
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
    pub fn from_params(params: &[(String, Param)]) -> Result<Self> {
        let p = LawParams::new(LAW, params, PARAMS)?;
        let get = |name: &str| p.number(name);
        let bb = [
            get("sj_bb_kini")?,
            get("sj_bb_vm")?,
            get("sj_bb_kwall")?,
            get("sj_bb_dmax")?,
        ];
        let closure = match (get("sj_kn")?, bb) {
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
            get("sj_ks")?.unwrap_or(0.0),
            get("sj_fric")?.unwrap_or(0.0),
            get("sj_da")?.unwrap_or(0.0),
            get("sj_rmul")?.unwrap_or(1.0),
            [
                get("sj_ten")?.unwrap_or(0.0),
                get("sj_coh")?.unwrap_or(0.0),
                get("sj_fa")?.unwrap_or(0.0),
            ],
        );
        let law = SmoothJointLaw {
            geometric: p.flag("sj_geom")?,
            mobilised: p.flag("sj_mob")?,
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
            tan_psi: sj_da.tan(),
            tan_phi: strength[2].tan(),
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
        check_angle(LAW, "sj_da", self.sj_da)?;
        check_angle(LAW, "sj_fa", self.sj_fa)?;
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
            area: scale * 2.0 * self.sj_rmul * r,
            nj: [nj[0] as f32, nj[1] as f32],
            ..SmoothJointState::default()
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
            if s.ref_lateral.is_finite() {
                // The closure is recomputed from the offset each step: move it instead, and count
                // the slip (the dilation) from where the bond is installed.
                s.ref_lateral = (dy * n[0] - dx * n[1]) as f32;
                s.offset = (s.geo as f64 - s.delta) as f32;
            }
            s.ramp_cut = 0;
            s.on_ramp = false;
            s.fn_across = 0.0;
        }
    }
}
