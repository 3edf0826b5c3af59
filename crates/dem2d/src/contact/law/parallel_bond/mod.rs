//! The linear parallel bond (Potyondy & Cundall 2004; PFC "linearpbond").
//! docs/models/parallel_bond.md has the equations, the derivations and what was checked against
//! PFC.
//!
//! A linear contact (exactly [`LinearLaw`]: no tension, Coulomb slip) acts in parallel with a
//! bond: a strip of cement of radius R = pb_rmul min(r1, r2) centred on the contact point. In 2D
//! with t = 1 m the bond section has area A = 2 R t and second moment I = (2/3) R^3 t.
//! Bond stiffness per unit area (Pa/m), given directly (pb_kn, pb_ks) or by the deformability
//! method: kn_b = E_b / L with L = r1 + r2 (particle-wall: L = r), ks_b = kn_b / kappa_b.
//!
//! Incremental update each step (du_n closing-positive overlap increment, du_s the shear
//! displacement increment along t, dtheta = (w_b - w_a) dt):
//!   Fn_b += kn_b A du_n,   Fs_b -= ks_b A du_s,   M_b -= kn_b I dtheta.
//! Fn_b is compression positive, like the linear normal force; Fs_b is along t = (-n_y, n_x) as
//! the force on body b, like the linear shear force. M_b is the couple the bond puts on body b
//! (body a gets -M_b): with the minus sign above, a relative rotation w_b - w_a > 0 gives
//! M_b < 0 on b and > 0 on a, which resists it.
//!
//! Rim stresses (tension positive, as PFC writes them):
//!   sigma = -Fn_b / A + beta |M_b| R / I,   tau = |Fs_b| / A,   beta = pb_mcf in [0, 1].
//! Failure, checked after the update: tension if sigma >= sigma_c (pb_ten); otherwise shear if
//! tau >= tau_c = c - sigma_t tan(phi_b), with sigma_t = min(-Fn_b / A, sigma_c) the mean normal
//! stress, tension positive (PFC's shear strength uses the force part only and caps it at the
//! tensile strength; compression raises tau_c). A broken bond loses its force, moment and
//! stiffness at once and the contact goes on as the linear law (residual friction).

pub mod lanes;
#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

use crate::contact::interface::{
    ContactLaw, CrackMode, FailureInfo, Geometry, LawHooks, LawOutput, Pair,
};
use crate::contact::law::linear::{self, LinearLaw, LinearState};
use crate::contact::params::{check_angle, LawParams, Param};
use crate::error::{Error, Result};

const LAW: &str = "linear_pbond";

/// Bond stiffness per unit bond area.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum BondStiffness {
    /// Normal and shear stiffness in Pa/m, the same for every bond.
    Direct { kn: f64, ks: f64 },
    /// Deformability method: bond effective modulus E_b (Pa) and stiffness ratio kn_b / ks_b.
    Deformability { emod: f64, kratio: f64 },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParallelBondLaw {
    /// The linear part, with the linear law's parameters and behaviour.
    pub linear: LinearLaw,
    pub bond: BondStiffness,
    /// Tensile strength sigma_c (Pa).
    pub pb_ten: f64,
    /// Cohesion c (Pa).
    pub pb_coh: f64,
    /// Friction angle phi_b (rad; PFC takes degrees).
    pub pb_fa: f64,
    /// Moment contribution factor beta in [0, 1]; PFC's default 1 counts the full bending stress.
    pub pb_mcf: f64,
    /// Bond radius multiplier lambda > 0; PFC's default 1 makes the bond as wide as the smaller disc.
    pub pb_rmul: f64,
}

/// Per-contact state: the linear part's state, and the bond while there is one. The bond lives
/// behind a box, allocated once when it is installed, so that the many contacts that never carry
/// a bond (every contact of an unbonded packing, every contact formed after bonding) cost no more
/// than a linear contact: the state enum is sized by its largest variant.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ParallelBondState {
    pub lin: LinearState,
    pub bond: Option<Box<Bond>>,
}

/// An intact bond. Radius and stiffness are fixed when it is installed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Bond {
    /// Bond radius R (m).
    pub radius: f64,
    /// Bond stiffness per area (Pa/m).
    pub kn_b: f64,
    pub ks_b: f64,
    /// Bond normal force (compression positive), shear force along t (on b), couple on b.
    pub fn_b: f64,
    pub fs_b: f64,
    pub m_b: f64,
}

impl Bond {
    /// Elastic energy held in the bond: Fn^2 / (2 kn A) + Fs^2 / (2 ks A) + M^2 / (2 kn I).
    pub fn strain_energy(&self) -> f64 {
        let (a, i) = self.area_inertia();
        let mut e = 0.5 * self.fn_b * self.fn_b / (self.kn_b * a)
            + 0.5 * self.m_b * self.m_b / (self.kn_b * i);
        if self.ks_b > 0.0 {
            e += 0.5 * self.fs_b * self.fs_b / (self.ks_b * a);
        }
        e
    }

    /// Bond area A = 2 R t and second moment I = (2/3) R^3 t, t = 1 m.
    #[inline]
    pub fn area_inertia(&self) -> (f64, f64) {
        area_inertia(self.radius)
    }
}

// What follows is the bond's arithmetic, which `force` and `failure` here and the batch form
// (`lanes.rs`) all call, so that the two forms give the same bits by construction.

/// Area A = 2 R t and second moment I = (2/3) R^3 t (t = 1 m) of a bond of radius `r`.
#[inline(always)]
pub(crate) fn area_inertia(r: f64) -> (f64, f64) {
    (2.0 * r, 2.0 / 3.0 * r * r * r)
}

/// The bond's normal force, shear force and moment after one step of relative motion (normal
/// and tangential velocity `vn`, `vt`, relative angular velocity `dw`), for bond stiffnesses
/// per area `kn_b`, `ks_b` and the bond's area and second moment `a`, `i`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn bond_step(
    [fn_b, fs_b, m_b]: [f64; 3],
    kn_b: f64,
    ks_b: f64,
    (a, i): (f64, f64),
    vn: f64,
    vt: f64,
    dw: f64,
    dt: f64,
) -> [f64; 3] {
    [
        fn_b - kn_b * a * vn * dt,
        fs_b - ks_b * a * vt * dt,
        m_b - kn_b * i * dw * dt,
    ]
}

/// The rim stresses of a bond (file header): mean tension -Fn / A, the largest rim tension
/// sigma (with the moment's share `mcf`) and the shear stress |Fs| / A.
#[inline(always)]
pub(crate) fn rim_stresses(
    [fn_b, fs_b, m_b]: [f64; 3],
    r: f64,
    (a, i): (f64, f64),
    mcf: f64,
) -> (f64, f64, f64) {
    let mean_tension = -fn_b / a;
    let sigma = mean_tension + mcf * m_b.abs() * r / i;
    let tau = fs_b.abs() / a;
    (mean_tension, sigma, tau)
}

/// The Coulomb shear strength c - min(mean tension, sigma_c) tan(phi).
#[inline(always)]
pub(crate) fn shear_strength(coh: f64, ten: f64, tan_fa: f64, mean_tension: f64) -> f64 {
    coh - mean_tension.min(ten) * tan_fa
}

impl ParallelBondState {
    pub fn bonded(&self) -> bool {
        self.bond.is_some()
    }
}

/// Names the bond part adds to the linear part's [`linear::PARAMS`].
pub const BOND_PARAMS: &[&str] = &[
    "pb_emod",
    "pb_kratio",
    "pb_kn",
    "pb_ks",
    "pb_ten",
    "pb_coh",
    "pb_fa",
    "pb_mcf",
    "pb_rmul",
];

/// The linear part's errors name `linear.x`; the user wrote `linear_pbond.x`.
fn rename(e: Error) -> Error {
    match e {
        Error::Invalid { field, reason } if field.starts_with("linear") => Error::Invalid {
            field: field.replacen("linear", LAW, 1),
            reason,
        },
        e => e,
    }
}

impl ParallelBondLaw {
    pub fn from_params(params: &[(String, Param)]) -> Result<Self> {
        // One check over every name, so an unknown name is reported with the full list.
        let known: Vec<&str> = linear::PARAMS.iter().chain(BOND_PARAMS).copied().collect();
        let p = LawParams::new(LAW, params, &known)?;
        let linear = LinearLaw::from_params(&p.subset(linear::PARAMS)).map_err(rename)?;
        let get = |name: &str| p.number(name);
        let bond =
            match (
                get("pb_kn")?,
                get("pb_ks")?,
                get("pb_emod")?,
                get("pb_kratio")?,
            ) {
                (Some(kn), ks, None, None) => BondStiffness::Direct {
                    kn,
                    ks: ks.unwrap_or(kn),
                },
                (None, None, Some(emod), kratio) => BondStiffness::Deformability {
                    emod,
                    kratio: kratio.unwrap_or(1.0),
                },
                _ => return Err(Error::invalid(
                    LAW,
                    "give the bond stiffness as pb_kn (and optionally pb_ks, Pa/m) or as pb_emod \
                     (and optionally pb_kratio), not both",
                )),
            };
        let required = |name: &str| {
            get(name)?.ok_or_else(|| {
                Error::invalid(
                    format!("{LAW}.{name}"),
                    "is required (a bond strength in Pa)",
                )
            })
        };
        let law = ParallelBondLaw {
            linear,
            bond,
            pb_ten: required("pb_ten")?,
            pb_coh: required("pb_coh")?,
            pb_fa: get("pb_fa")?.unwrap_or(0.0),
            pb_mcf: get("pb_mcf")?.unwrap_or(1.0),
            pb_rmul: get("pb_rmul")?.unwrap_or(1.0),
        };
        law.validate()?;
        Ok(law)
    }

    pub fn validate(&self) -> Result<()> {
        self.linear.validate().map_err(rename)?;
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
        match self.bond {
            BondStiffness::Direct { kn, ks } => {
                check("pb_kn", kn, kn > 0.0, "> 0 (Pa/m)")?;
                check("pb_ks", ks, ks >= 0.0, ">= 0 (Pa/m)")?;
            }
            BondStiffness::Deformability { emod, kratio } => {
                check("pb_emod", emod, emod > 0.0, "> 0 (Pa)")?;
                check("pb_kratio", kratio, kratio > 0.0, "> 0")?;
            }
        }
        check("pb_ten", self.pb_ten, self.pb_ten >= 0.0, ">= 0 (Pa)")?;
        check("pb_coh", self.pb_coh, self.pb_coh >= 0.0, ">= 0 (Pa)")?;
        check_angle(LAW, "pb_fa", self.pb_fa)?;
        let mcf = self.pb_mcf;
        check("pb_mcf", mcf, (0.0..=1.0).contains(&mcf), "in [0, 1]")?;
        check("pb_rmul", self.pb_rmul, self.pb_rmul > 0.0, "> 0")?;
        Ok(())
    }

    /// Bond radius and stiffness per area (R, kn_b, ks_b) for a pair of bodies.
    /// A fresh bond (zero force and moment) between these bodies.
    pub fn new_bond(&self, pair: Pair) -> Bond {
        let (radius, kn_b, ks_b) = self.bond_for(pair);
        Bond {
            radius,
            kn_b,
            ks_b,
            ..Bond::default()
        }
    }

    pub fn bond_for(&self, pair: Pair) -> (f64, f64, f64) {
        let (r, l) = match pair {
            Pair::Particles { ra, rb } => (ra.min(rb), ra + rb),
            Pair::Wall { r } => (r, r),
        };
        let (kn, ks) = match self.bond {
            BondStiffness::Direct { kn, ks } => (kn, ks),
            BondStiffness::Deformability { emod, kratio } => (emod / l, emod / l / kratio),
        };
        (self.pb_rmul * r, kn, ks)
    }

    /// Failure check on the updated bond (see the file header); None while it holds.
    #[inline]
    fn failure(&self, s: &Bond) -> Option<FailureInfo> {
        let (a, i) = s.area_inertia();
        let (mean_tension, sigma, tau) =
            rim_stresses([s.fn_b, s.fs_b, s.m_b], s.radius, (a, i), self.pb_mcf);
        let mode = if sigma >= self.pb_ten {
            CrackMode::Tension
        } else {
            let tan_fa = self.pb_fa.tan();
            let tau_c = shear_strength(self.pb_coh, self.pb_ten, tan_fa, mean_tension);
            if tau < tau_c {
                return None;
            }
            CrackMode::Shear
        };
        Some(FailureInfo {
            mode,
            normal_stress: s.fn_b / a,
            shear_stress: tau,
            width: 2.0 * s.radius,
            energy: s.strain_energy(),
        })
    }
}

impl ContactLaw for ParallelBondLaw {
    type State = ParallelBondState;

    fn new_state(&self, pair: Pair) -> ParallelBondState {
        ParallelBondState {
            lin: self.linear.new_state(pair),
            bond: None,
        }
    }

    #[inline]
    fn force(&self, g: &Geometry, s: &mut ParallelBondState) -> LawOutput {
        // The linear part handles its own opening (no force, no history while apart).
        let mut out = self.linear.force(g, &mut s.lin);
        let Some(b) = s.bond.as_deref_mut() else {
            return out;
        };
        let n = g.n;
        let t = g.t();
        let vn = g.dv[0] * n[0] + g.dv[1] * n[1]; // > 0 when separating
        let vt = g.dv[0] * t[0] + g.dv[1] * t[1];
        [b.fn_b, b.fs_b, b.m_b] = bond_step(
            [b.fn_b, b.fs_b, b.m_b],
            b.kn_b,
            b.ks_b,
            b.area_inertia(),
            vn,
            vt,
            g.dw,
            g.dt,
        );
        if let Some(f) = self.failure(b) {
            s.bond = None; // force, moment and stiffness vanish; the linear part goes on
            out.failed = Some(f);
            return out;
        }
        out.f[0] += b.fn_b * n[0] + b.fs_b * t[0];
        out.f[1] += b.fn_b * n[1] + b.fs_b * t[1];
        out.couple += b.m_b;
        out
    }

    #[inline]
    fn open(&self, s: &mut ParallelBondState) {
        // Only reached for a non-persistent, hence unbonded, contact.
        self.linear.open(&mut s.lin);
    }

    #[inline]
    fn stiffness(&self, s: &ParallelBondState) -> (f64, f64) {
        let (kt, ks) = self.linear.stiffness(&s.lin);
        match s.bond.as_deref() {
            None => (kt, ks),
            Some(b) => {
                let (a, _) = b.area_inertia();
                (kt + (b.kn_b + b.ks_b) * a, ks + b.ks_b * a)
            }
        }
    }

    #[inline]
    fn rotational_stiffness(&self, s: &ParallelBondState) -> f64 {
        s.bond
            .as_deref()
            .map_or(0.0, |b| b.kn_b * b.area_inertia().1)
    }

    #[inline]
    fn persistent(&self, s: &ParallelBondState) -> bool {
        s.bond.is_some()
    }

    fn strain_energy(&self, s: &ParallelBondState) -> f64 {
        self.linear.strain_energy(&s.lin) + s.bond.as_deref().map_or(0.0, Bond::strain_energy)
    }

    #[inline]
    fn active(&self, s: &ParallelBondState) -> bool {
        s.bond.is_some() || self.linear.active(&s.lin)
    }

    fn normal_shear(&self, s: &ParallelBondState) -> (f64, f64) {
        let (fn_, fs) = self.linear.normal_shear(&s.lin);
        match s.bond.as_deref() {
            Some(b) => (fn_ + b.fn_b, fs + b.fs_b),
            None => (fn_, fs),
        }
    }
}

/// Bonds are installed once, on the contacts that exist when the specimen is ready
/// (docs/models/parallel_bond.md), with zero force and moment.
impl LawHooks for ParallelBondLaw {
    const BONDS: bool = true;

    fn install_bond(&self, s: &mut ParallelBondState, ra: f64, rb: f64, _: f64, _: f64) -> bool {
        if s.bond.is_some() {
            return false;
        }
        s.bond = Some(Box::new(self.new_bond(Pair::Particles { ra, rb })));
        true
    }

    fn bonded(&self, s: &ParallelBondState) -> bool {
        s.bonded()
    }
}
