//! The linear contact model (Cundall & Strack 1979; PFC "linear"). docs/models/linear.md.
//!
//! Normal: Fn = kn u_n (absolute form), no tension. Shear: incremental, Fs* = Fs - ks du_s,
//! Coulomb limit |Fs| <= mu Fn (slip). Optional dashpots in normal and shear with critical damping
//! ratios beta_n, beta_s: c = 2 beta sqrt(m_eff k). Stiffness either given directly (kn, ks in
//! N/m) or by the deformability method: kn = A E* / L with A = 2 r t (t = 1 m), r = min(r1, r2),
//! L = r1 + r2 (particle-wall: r = r1, L = r1), and ks = kn / kappa*.
//!
//! Sign conventions: Fn is compression positive. The shear force is stored as a scalar along the
//! current tangent t = (-n_y, n_x); in 2D that is the same as rotating the stored shear vector
//! with the contact normal.

pub mod lanes;
#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

use crate::contact::interface::{ContactLaw, Geometry, LawHooks, LawOutput, Pair};
use crate::contact::params::{LawParams, Param};
use crate::error::{Error, Result};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Stiffness {
    /// Normal and shear stiffness in N/m, the same for every contact.
    Direct { kn: f64, ks: f64 },
    /// Deformability method: effective modulus E* (Pa) and stiffness ratio kn/ks.
    Deformability { emod: f64, kratio: f64 },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearLaw {
    pub stiffness: Stiffness,
    /// Friction coefficient mu (>= 0).
    pub fric: f64,
    /// Normal and shear critical damping ratios of the dashpots (0 = no dashpot).
    pub dp_nratio: f64,
    pub dp_sratio: f64,
}

/// Per-contact state: stiffness fixed at creation (as PFC does), the stored shear force, and the
/// last elastic normal force (dashpot force excluded) for output and strain energy.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LinearState {
    pub kn: f64,
    pub ks: f64,
    pub fs: f64,
    pub fn_: f64,
}

pub const PARAMS: &[&str] = &[
    "kn",
    "ks",
    "emod",
    "kratio",
    "fric",
    "dp_nratio",
    "dp_sratio",
];

impl LinearLaw {
    pub fn from_params(params: &[(String, Param)]) -> Result<Self> {
        let p = LawParams::new("linear", params, PARAMS)?;
        let (kn, ks, emod, kratio) = (
            p.number("kn")?,
            p.number("ks")?,
            p.number("emod")?,
            p.number("kratio")?,
        );
        let (fric, dpn, dps) = (
            p.number("fric")?,
            p.number("dp_nratio")?,
            p.number("dp_sratio")?,
        );
        let stiffness =
            match (kn, ks, emod, kratio) {
                (Some(kn), ks, None, None) => {
                    let ks = ks.unwrap_or(kn);
                    Stiffness::Direct { kn, ks }
                }
                (None, None, Some(emod), kratio) => Stiffness::Deformability {
                    emod,
                    kratio: kratio.unwrap_or(1.0),
                },
                _ => return Err(Error::invalid(
                    "linear",
                    "give either kn (and optionally ks) or emod (and optionally kratio), not both",
                )),
            };
        let law = LinearLaw {
            stiffness,
            fric: fric.unwrap_or(0.0),
            dp_nratio: dpn.unwrap_or(0.0),
            dp_sratio: dps.unwrap_or(0.0),
        };
        law.validate()?;
        Ok(law)
    }

    pub fn validate(&self) -> Result<()> {
        let pos = |f: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(
                    format!("linear.{f}"),
                    format!("{v} must be > 0"),
                ))
            }
        };
        let nonneg = |f: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(
                    format!("linear.{f}"),
                    format!("{v} must be >= 0"),
                ))
            }
        };
        match self.stiffness {
            Stiffness::Direct { kn, ks } => {
                pos("kn", kn)?;
                nonneg("ks", ks)?;
            }
            Stiffness::Deformability { emod, kratio } => {
                pos("emod", emod)?;
                pos("kratio", kratio)?;
            }
        }
        nonneg("fric", self.fric)?;
        nonneg("dp_nratio", self.dp_nratio)?;
        nonneg("dp_sratio", self.dp_sratio)?;
        Ok(())
    }

    /// Contact stiffness (kn, ks) for a pair of bodies.
    pub fn stiffness_for(&self, pair: Pair) -> (f64, f64) {
        match self.stiffness {
            Stiffness::Direct { kn, ks } => (kn, ks),
            Stiffness::Deformability { emod, kratio } => {
                let (r, l) = match pair {
                    Pair::Particles { ra, rb } => (ra.min(rb), ra + rb),
                    Pair::Wall { r } => (r, r),
                };
                let kn = 2.0 * r * emod / l; // A = 2 r t with t = 1 m
                (kn, kn / kratio)
            }
        }
    }
}

/// The dashpot-free step of a touching contact (overlap > 0), which `force` and the batch form
/// (`lanes.rs`) both call, so that the two give the same bits by construction: the elastic
/// normal force kn u_n and the shear force after its increment -ks v_t dt, limited by Coulomb
/// friction on the elastic normal force, with the friction work of the slip. Returns (Fs, Fn,
/// friction work).
#[inline(always)]
pub(crate) fn elastic_step(
    kn: f64,
    ks: f64,
    fs: f64,
    fric: f64,
    overlap: f64,
    vt: f64,
    dt: f64,
) -> (f64, f64, f64) {
    let fn_el = kn * overlap;
    let fs_trial = fs - ks * vt * dt;
    let limit = fric * fn_el;
    let slip = fs_trial.abs() > limit;
    let fs_new = if slip {
        limit.copysign(fs_trial)
    } else {
        fs_trial
    };
    // Work of the friction force over the slip displacement (|Fs*| - limit) / ks.
    let friction = if slip && ks > 0.0 {
        limit * (fs_trial.abs() - limit) / ks
    } else {
        0.0
    };
    (fs_new, fn_el, friction)
}

impl ContactLaw for LinearLaw {
    type State = LinearState;

    fn new_state(&self, pair: Pair) -> LinearState {
        let (kn, ks) = self.stiffness_for(pair);
        LinearState {
            kn,
            ks,
            fs: 0.0,
            fn_: 0.0,
        }
    }

    #[inline(always)]
    fn force(&self, g: &Geometry, s: &mut LinearState) -> LawOutput {
        if g.overlap <= 0.0 {
            self.open(s);
            return LawOutput::default();
        }
        let n = g.n;
        let t = g.t();
        let vn = g.dv[0] * n[0] + g.dv[1] * n[1]; // < 0 when closing
        let vt = g.dv[0] * t[0] + g.dv[1] * t[1];
        let mut out = LawOutput::default();
        let (fs, fn_el, friction) = elastic_step(s.kn, s.ks, s.fs, self.fric, g.overlap, vt, g.dt);
        s.fs = fs;
        out.friction = friction;

        // Dashpots: forces opposing the relative velocity; the normal one may not pull.
        let mut fn_total = fn_el;
        let mut fs_total = s.fs;
        if self.dp_nratio > 0.0 {
            let cn = 2.0 * self.dp_nratio * (s.kn / g.inv_m_sum).sqrt();
            let fd = (-cn * vn).max(-fn_el); // total normal force stays >= 0
            fn_total += fd;
            out.dashpot += -fd * vn * g.dt;
        }
        if self.dp_sratio > 0.0 {
            let cs = 2.0 * self.dp_sratio * (s.ks / g.inv_m_sum).sqrt();
            let fd = -cs * vt;
            fs_total += fd;
            out.dashpot += -fd * vt * g.dt;
        }
        s.fn_ = fn_el;
        out.f = [
            fn_total * n[0] + fs_total * t[0],
            fn_total * n[1] + fs_total * t[1],
        ];
        out
    }

    #[inline]
    fn open(&self, s: &mut LinearState) {
        // The contact carries nothing and forgets its shear history, as PFC deletes it.
        s.fs = 0.0;
        s.fn_ = 0.0;
    }

    #[inline]
    fn stiffness(&self, s: &LinearState) -> (f64, f64) {
        (s.kn + s.ks, s.ks)
    }

    fn strain_energy(&self, s: &LinearState) -> f64 {
        let mut e = 0.5 * s.fn_ * s.fn_ / s.kn;
        if s.ks > 0.0 {
            e += 0.5 * s.fs * s.fs / s.ks;
        }
        e
    }

    #[inline]
    fn active(&self, s: &LinearState) -> bool {
        s.fn_ > 0.0
    }

    fn normal_shear(&self, s: &LinearState) -> (f64, f64) {
        (s.fn_, s.fs)
    }
}

impl LawHooks for LinearLaw {}
