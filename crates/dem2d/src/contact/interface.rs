//! What a contact law sees and returns: the contact's kinematics ([`Geometry`]), the kind of pair
//! ([`Pair`]), the law's output ([`LawOutput`], with a bond failure's [`FailureInfo`]), the
//! [`ContactLaw`] trait every law implements, a joint contact's place at its joint's reference
//! ([`Reference`]), and the parameter reader the laws share.

use serde::{Deserialize, Serialize};

use crate::error::Result;

/// A pair across a joint at the joint's reference positions X (`crate::joints`, "Reference").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// Its extent overlap along n_j, max(0, r_a + r_b - (X_b - X_a) . n_j): the closure the
    /// surfaces had there, which the pair does not carry.
    pub offset: f64,
    /// Its lateral separation (X_b - X_a) . t_j, t_j = (-n_j.y, n_j.x): where the joint's slip at
    /// the pair is counted from.
    pub lateral: f64,
}

/// How a bond failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CrackMode {
    /// The rim normal stress reached the tensile strength.
    Tension,
    /// The shear stress reached the Coulomb shear strength.
    Shear,
}

/// Kinematics of one contact at the current step. Body a is the first particle (or the wall),
/// body b the second particle. The normal `n` points from a to b.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Unit normal from a to b.
    pub n: [f64; 2],
    /// Overlap r_a + r_b - d (m); > 0 when touching.
    pub overlap: f64,
    /// Velocity of b's material point at the contact relative to a's (m/s).
    pub dv: [f64; 2],
    /// Angular velocity of b relative to a (rad/s).
    pub dw: f64,
    pub ra: f64,
    pub rb: f64,
    /// 1/m_a + 1/m_b with inertial masses (for a wall, 1/m_b): dashpots use m_eff = 1/inv_m_sum.
    pub inv_m_sum: f64,
    pub dt: f64,
}

impl Geometry {
    /// Tangent t = (-n_y, n_x): the shear direction.
    #[inline]
    pub fn t(&self) -> [f64; 2] {
        [-self.n[1], self.n[0]]
    }
}

/// A particle pair's lever arms from each centre to the contact point (the middle of the
/// overlap, along the normal `n` from a to b) and the velocity of b's material point there
/// relative to a's, from each disc's (vx, vy, w). The force pass's pair kernel and the batch
/// forms both call it, so that their kinematics are the same bits by construction.
#[inline(always)]
pub(crate) fn pair_kinematics(
    ra: f64,
    rb: f64,
    overlap: f64,
    n: [f64; 2],
    [vxa, vya, wa]: [f64; 3],
    [vxb, vyb, wb]: [f64; 3],
) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let la = ra - 0.5 * overlap;
    let lb = rb - 0.5 * overlap;
    let ca = [la * n[0], la * n[1]];
    let cb = [-lb * n[0], -lb * n[1]];
    let dv = [
        (vxb - wb * cb[1]) - (vxa - wa * ca[1]),
        (vyb + wb * cb[0]) - (vya + wa * ca[0]),
    ];
    (ca, cb, dv)
}

/// The moments on a and on b of a force `f` on b (its opposite on a) applied at the contact
/// point, with lever arms `ca`, `cb`, and a pure couple `couple` on b (its opposite on a).
#[inline(always)]
pub(crate) fn pair_moments(ca: [f64; 2], cb: [f64; 2], f: [f64; 2], couple: f64) -> [f64; 2] {
    [
        -(ca[0] * f[1] - ca[1] * f[0]) - couple,
        (cb[0] * f[1] - cb[1] * f[0]) + couple,
    ]
}

/// What a law returns: the force on body b (the force on a is its negative) and a pure couple
/// on b (the couple on a is its negative), plus the energy it dissipated this step.
#[derive(Clone, Copy, Debug, Default)]
pub struct LawOutput {
    pub f: [f64; 2],
    /// A further force on b (its negative on a) that acts through the two centres, with no lever
    /// arm; read only for laws whose [`ContactLaw::central_forces`] is true (the geometric smooth
    /// joint's normal force).
    pub f_central: [f64; 2],
    pub couple: f64,
    /// Energy dissipated by friction (slip) this step (J per metre of thickness).
    pub friction: f64,
    /// Energy dissipated by viscous dashpots this step.
    pub dashpot: f64,
    /// Elastic energy put into the contact this step by no force's work (the smooth joint's
    /// mobilised start); an input to the energy books, like the boundary work.
    pub supplied: f64,
    /// Set on the step a bond breaks; the force above is already the unbonded one.
    pub failed: Option<FailureInfo>,
}

/// How and under which stresses a bond broke (Pa, bond-section averages).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FailureInfo {
    pub mode: CrackMode,
    /// Mean normal stress Fn_b / A, compression positive (a tension break has it < 0).
    pub normal_stress: f64,
    /// Shear stress |Fs_b| / A.
    pub shear_stress: f64,
    /// Bond width 2R (m): the bond is gone once the failure is reported, so it travels here.
    pub width: f64,
    /// Elastic energy the bond held when it failed (J per metre), released by the failure.
    pub energy: f64,
}

/// Whether a contact sits between two particles or between a particle and a wall. Laws use it
/// for the deformability method (a wall has no radius of its own: L = r).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pair {
    Particles { ra: f64, rb: f64 },
    Wall { r: f64 },
}

/// One family of contact laws. Each law lives in its own folder under `law/`.
pub trait ContactLaw {
    type State;
    /// The state of a contact that has just been created between these bodies.
    fn new_state(&self, pair: Pair) -> Self::State;
    /// Update the state and return the contact force for this step.
    fn force(&self, g: &Geometry, s: &mut Self::State) -> LawOutput;
    /// Stiffness this contact adds to each body, for the critical time step: (k_t, k_s) with
    /// k_t the translational stiffness (N/m, normal plus shear) and k_s the shear stiffness,
    /// which the caller turns into rotational stiffness k_s r^2 (plus any bond moment term
    /// the law adds to k_t's rotational partner through [`ContactLaw::rotational_stiffness`]).
    fn stiffness(&self, s: &Self::State) -> (f64, f64);
    /// Extra rotational stiffness (N m/rad) from a moment-carrying bond; zero for most laws.
    fn rotational_stiffness(&self, _s: &Self::State) -> f64 {
        0.0
    }
    /// Whether the contact must be kept while its bodies are apart (bonded contacts).
    fn persistent(&self, _s: &Self::State) -> bool {
        false
    }
    /// How far beyond touching (m) an unbonded particle-pair contact of radii `ra`, `rb` stays
    /// active (0: it opens where the discs part). Must stay below the neighbour list's margin
    /// (0.2 r_min by default), which lists pairs that close to within it.
    #[inline]
    fn reach(&self, _s: &Self::State, _ra: f64, _rb: f64) -> f64 {
        0.0
    }
    /// Whether contacts of this law may overlap deeply by design (smooth joints let discs pass
    /// through each other), so the blow-up guard must not judge them by their overlap.
    fn allows_overlap(&self) -> bool {
        false
    }
    /// Whether [`LawOutput::f_central`] may be nonzero: the force pass adds it with no lever arm.
    fn central_forces(&self) -> bool {
        false
    }
    /// Called instead of [`ContactLaw::force`] for a non-persistent contact whose bodies do not
    /// touch: forget any history (PFC deletes such contacts).
    fn open(&self, s: &mut Self::State);
    /// Elastic energy stored in the contact (J per metre).
    fn strain_energy(&self, s: &Self::State) -> f64;
    /// Whether the contact is currently carrying load (touching or bonded).
    fn active(&self, s: &Self::State) -> bool;
    /// Normal and shear force magnitudes in the contact frame (compression positive), for output.
    fn normal_shear(&self, s: &Self::State) -> (f64, f64);
}

/// What a law may do beyond one contact's force, each with a default that does nothing: the
/// world calls these rather than asking which law it has. A law that needs none of them
/// implements the trait with an empty body.
pub trait LawHooks: ContactLaw {
    /// Whether `World::install_bonds` may bond this law's contacts.
    const BONDS: bool = false;
    /// Whether a joint (`World::add_joint`) may use this law for its contacts.
    const JOINTS: bool = false;

    /// Bond a particle-pair contact between discs of radii `ra`, `rb` whose centres are `dx`,
    /// `dy` = x_b - x_a apart; false, changing nothing, if it is bonded already.
    fn install_bond(&self, _s: &mut Self::State, _ra: f64, _rb: f64, _dx: f64, _dy: f64) -> bool {
        false
    }

    /// Whether the contact holds an intact bond (the bond counts).
    fn bonded(&self, _s: &Self::State) -> bool {
        false
    }

    /// The state of a new contact across a joint whose normal, oriented from a's side into b's,
    /// is `nj`, and whose section is `scale` times the law's own (the joint's factor);
    /// `reference`: the pair at the joint's reference positions, if the joint has one
    /// (`crate::joints`, "Reference").
    fn new_joint_state(
        &self,
        pair: Pair,
        _nj: [f64; 2],
        _scale: f64,
        _reference: Option<Reference>,
    ) -> Self::State {
        self.new_state(pair)
    }

    /// A joint law's own section for a contact between discs of radii `ra`, `rb` (m^2 per
    /// metre), before the joint's factor: what `World::normalize_joint_sections` scales. None
    /// for a law without one.
    fn natural_section(&self, _ra: f64, _rb: f64) -> Option<f64> {
        None
    }

    /// Give a joint contact the section `area`, keeping its stresses (so its forces change by
    /// the ratio of the sections).
    fn set_section(&self, _s: &mut Self::State, _area: f64) {}

    /// An error if a particle-wall contact cannot use this law; `name` is the law's name.
    fn check_wall_use(&self, _name: &str) -> Result<()> {
        Ok(())
    }

    /// Whether the law wants [`LawHooks::after_force_pass`]: asked for every law at every step,
    /// so it must be cheap.
    fn after_force_pass_wanted(&self) -> bool {
        false
    }

    /// After each force pass, the states of the law's particle-particle contacts in list
    /// order (so that whatever it sums does not depend on the thread count); the law may
    /// update its own parameters from them for the next pass.
    fn after_force_pass<'a>(&mut self, _states: impl Iterator<Item = &'a Self::State>)
    where
        Self::State: 'a,
    {
    }
}
