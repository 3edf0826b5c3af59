//! Mobilised start (`sj_mob = true`; off by default, and then nothing below runs). A pair that starts
//! to carry load starts with no shear force and needs mu sigma / ks of slip to reach its friction
//! limit; when that is longer than a pair lives (its lateral window, ~sqrt(2 (r_a + r_b) D) in
//! geometric mode), a sliding joint's contacts part before they are mobilised and the joint slides
//! below mu sigma_n (docs/shear.md, "Known limits"). With the option, a pair in the entry half of
//! its window keeps at least the joint's mean mobilisation m times its friction limit:
//!   Fs >= m mu Fn (along sign(m)),  m = sum(Fs) / sum(mu Fn), clipped to [-1, 1],
//! summed over the law's loaded unbonded contacts at the previous force pass
//! (`hooks.rs`; Fs is the force on the side-2 body along the joint's own tangent
//! whichever body is a, so the sum needs no sign fix). The entry half: the pair's lateral offset
//! (x_b - x_a) . t_j has the sign of m, i.e. the joint's slip (which Fs resists) carries the pair
//! towards the centre of its window, where its share of the joint (its normal force) grows. A start
//! value alone, m mu Fn at the first loaded pass, would do nothing: the normal force starts at 0
//! (the creation ramp, or the closure from 0 in incremental mode). Why: the joint's shear
//! displacement is the joint's, not the pair's; on a continuous surface the area a pair takes over
//! carries the joint's stress ratio. A joint at rest (m ~ 0) behaves as without the option; a
//! sliding joint (m -> 1) makes its contacts at the limit. Only entry-half pairs are raised, so at
//! rest the raised half is averaged with the other and m cannot ratchet away from the contacts' own
//! state (raising every pair for its whole life did: measured, a 7 MPa planar joint ran away to m =
//! -1). The shear spring energy the floor adds is work no force did: each pass returns it
//! (`LawOutput::supplied`) and the energy books carry it as an input. Particle-particle contacts
//! only (`World::add_wall` refuses such a law: a wall contact has no lateral window).

use super::{SmoothJointLaw, SmoothJointState};
use crate::contact::interface::{Geometry, LawOutput};

impl SmoothJointLaw {
    /// Mobilised start (module doc): the trial shear force, raised to the floor m mu Fn along
    /// sign(m) while the pair is in the entry half of its lateral window for the joint's slip
    /// direction; the spring energy the raise adds goes to `out.supplied`. `fn_` is this pass's
    /// normal force before slip.
    #[inline]
    pub(super) fn mobilise(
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
}
