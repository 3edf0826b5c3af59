//! What the smooth joint does beyond one contact's force: it is the law of joints and may be
//! bonded; walls may not use its geometric closure or its mobilised start; and after each force
//! pass the mobilised start takes the joint's mean mobilisation from its contacts.

use super::{SmoothJointLaw, SmoothJointState};
use crate::contact::interface::{LawHooks, Pair, Reference};
use crate::error::{Error, Result};

impl LawHooks for SmoothJointLaw {
    const BONDS: bool = true;
    const JOINTS: bool = true;

    /// A bonded smooth joint starts from its current forces, as a new bond would.
    fn install_bond(&self, s: &mut SmoothJointState, ra: f64, rb: f64, dx: f64, dy: f64) -> bool {
        if s.bonded {
            return false;
        }
        self.rebase_for_bond(s, ra, rb, dx, dy);
        s.bonded = true;
        true
    }

    fn bonded(&self, s: &SmoothJointState) -> bool {
        s.bonded
    }

    #[inline]
    fn new_joint_state(
        &self,
        pair: Pair,
        nj: [f64; 2],
        scale: f64,
        reference: Option<Reference>,
    ) -> SmoothJointState {
        let mut s = SmoothJointLaw::new_joint_state(self, pair, nj, scale);
        if let (true, Some(r)) = (self.geometric, reference) {
            // The closure starts at minus what the surfaces already overlapped at the reference
            // (closure.rs, "Reference"); the slip is counted from the pair's lateral place there.
            s.offset = r.offset as f32;
            s.ref_lateral = r.lateral as f32;
            s.delta = -(s.offset as f64);
        }
        s
    }

    /// PFC's section 2 lambda min(r1, r2).
    fn natural_section(&self, ra: f64, rb: f64) -> Option<f64> {
        Some(2.0 * self.sj_rmul * ra.min(rb))
    }

    fn set_section(&self, s: &mut SmoothJointState, area: f64) {
        s.fs *= area / s.area;
        s.area = area;
    }

    /// The mobilised start and the geometric closure both read the second disc of the pair,
    /// which a wall contact does not have.
    fn check_wall_use(&self, name: &str) -> Result<()> {
        if self.mobilised {
            return Err(Error::invalid(
                format!("wall law {name}"),
                "is a smooth joint with the mobilised start (sj_mob = true), which needs a \
                 pair's lateral window across the joint; a wall contact has none",
            ));
        }
        if self.geometric {
            return Err(Error::invalid(
                format!("wall law {name}"),
                "is a smooth joint with geometric closure (sj_geom = true), which needs two \
                 discs' extents along the joint normal; a wall has none",
            ));
        }
        Ok(())
    }

    fn after_force_pass_wanted(&self) -> bool {
        self.mobilised
    }

    /// The mean mobilisation m = sum(Fs) / sum(mu Fn) over the loaded unbonded contacts, which
    /// the next pass gives its entry-half pairs as a floor (`mobilised.rs`).
    fn after_force_pass<'a>(&mut self, states: impl Iterator<Item = &'a SmoothJointState>) {
        let (mut fs, mut limit) = (0.0f64, 0.0f64);
        for s in states {
            if s.bonded || s.delta <= 0.0 {
                continue;
            }
            let fn_ = self.normal_force(s);
            if fn_ > 0.0 {
                fs += s.fs;
                limit += self.sj_fric * fn_;
            }
        }
        self.mob = if limit > 0.0 {
            (fs / limit).clamp(-1.0, 1.0)
        } else {
            0.0
        };
    }
}
