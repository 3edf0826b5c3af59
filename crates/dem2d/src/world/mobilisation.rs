//! The smooth joint's mobilised start (`sj_mob = 1`, docs/models/smooth_joint.md): after each
//! force pass, every such law's mean mobilisation m = sum(Fs) / sum(mu Fn) over its loaded
//! unbonded contacts, which the next pass gives its entry-half pairs as a floor.
//!
//! One serial pass over the particle-particle contacts in list order (`World::add_wall` refuses
//! such a law), so the sums do not depend on the thread count, and from the contacts' states
//! only, so a restored checkpoint (which carries m with its law) goes on as the original. The scalar Fs is the force on the
//! side-2 body along the joint's tangent whichever body is a (swapping a and b flips n_j, t_j
//! and the force on b), so contacts add up with no sign fix.

use super::World;
use crate::contact::{ContactState, Law};

impl World {
    /// Set each mobilised smooth-joint law's `mob` from the last force pass; nothing to do (one
    /// look at the laws) when none has the option on.
    pub(crate) fn update_mobilisation(&mut self) {
        let on = |l: &Law| matches!(l, Law::SmoothJoint(sj) if sj.mobilised);
        if !self.laws.iter().any(on) {
            return;
        }
        // (sum Fs, sum mu Fn) per law.
        let mut sums = vec![[0.0f64; 2]; self.laws.len()];
        let list = &self.pp;
        for (c, st) in list.state.iter().enumerate() {
            let l = list.law[c] as usize;
            let (Some(Law::SmoothJoint(law)), ContactState::SmoothJoint(s)) =
                (self.laws.get(l), st)
            else {
                continue;
            };
            if !law.mobilised || s.bonded || s.delta <= 0.0 {
                continue;
            }
            let fn_ = law.normal_force(s);
            if fn_ > 0.0 {
                sums[l][0] += s.fs;
                sums[l][1] += law.sj_fric * fn_;
            }
        }
        for (law, [fs, limit]) in self.laws.iter_mut().zip(sums) {
            if let Law::SmoothJoint(sj) = law {
                if sj.mobilised {
                    sj.mob = if limit > 0.0 {
                        (fs / limit).clamp(-1.0, 1.0)
                    } else {
                        0.0
                    };
                }
            }
        }
    }
}
