//! The smooth joint's force update (the module header of `mod.rs` states the rules): closure and
//! shear increments, bond failure, Coulomb slip with dilation, and the energy a break releases.

use super::closure::extent_overlap;
use super::ramp::{ramp, ramp_kept, ramp_reach, FULL, RAMP_STIFFNESS, REACH, REACH_STIFFNESS};
use super::{SmoothJointLaw, SmoothJointState};
use crate::contact::interface::{ContactLaw, CrackMode, FailureInfo, Geometry, LawOutput, Pair};

impl SmoothJointLaw {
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

    /// On the step a bond broke, the energy released: what the bonded state held (plus what the
    /// mobilised start supplied), less what the unbonded state keeps and what this step booked as
    /// friction.
    #[inline]
    fn book_release(&self, out: &mut LawOutput, held: Option<f64>, s: &SmoothJointState) {
        if let (Some(e0), Some(f)) = (held, out.failed.as_mut()) {
            f.energy = (e0 + out.supplied - self.strain_energy(s) - out.friction).max(0.0);
        }
    }

    /// Reference dilation: tan(psi) times the joint's slip at a referenced pair, i.e. its discs'
    /// lateral displacement since the reference (`lateral` now against `ref_lateral`) less the
    /// shear spring's elastic part |Fs| / (ks A). A pair that meets after the blocks slid takes
    /// the joint's dilation there, as it takes the joint's closure, where a per-contact sum
    /// would start again from 0 at every contact turnover.
    /// A bonded pair does not slip, so it does not dilate; a bond moves the lateral place to
    /// where it was installed (`rebase_for_bond`).
    #[inline]
    pub(super) fn reference_dilation(&self, s: &SmoothJointState, lateral: f64) -> f64 {
        if self.tan_psi == 0.0 || s.bonded {
            return 0.0;
        }
        let moved = (lateral - s.ref_lateral as f64).abs();
        let elastic = if self.sj_ks > 0.0 {
            s.fs.abs() / (self.sj_ks * s.area)
        } else {
            0.0
        };
        self.tan_psi * (moved - elastic).max(0.0)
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
        let referenced = self.geometric && s.ref_lateral.is_finite();
        if referenced {
            // The extent overlap less the reference's offset: the discs' approach since the
            // reference, plus the joint's dilation there (both from the centres, every step).
            ext = extent_overlap(g, n);
            s.geo = ext as f32;
            let lateral = (g.ra + g.rb - g.overlap) * (g.n[1] * n[0] - g.n[0] * n[1]);
            s.delta = s.geo as f64 - s.offset as f64 + self.reference_dilation(s, lateral);
        } else if self.geometric {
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
        // Geometric mode: the creation ramp (W = 1 but in the outer part of the lateral window;
        // for a referenced pair, but within its reach beyond touching).
        let reach = if referenced {
            REACH * g.ra.min(g.rb)
        } else {
            0.0
        };
        let r = if referenced {
            ramp_reach(g.overlap, reach)
        } else if self.geometric {
            ramp(g.overlap, ext)
        } else {
            FULL
        };
        // On the ramp the pair presses across the joint with more than W A sigma_n (the ramp's
        // own term, the gradient of W): friction is limited by that actual force.
        let fn_before = if r.on {
            self.ramped(s, r, g, ext, reach).2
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
                if !referenced {
                    // A referenced pair's dilation follows the joint's slip (next step's closure).
                    s.delta += self.tan_psi * slip;
                }
            }
        } else {
            s.fs = fs_trial;
        }
        let w_before = ramp_kept(s);
        if r.on {
            s.ramp_cut = r.cut;
            let (along_nj, along_n, across) = self.ramped(s, r, g, ext, reach);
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
        if referenced {
            // The share W changed without a force doing the work (see `ramped`): book it.
            out.supplied += (ramp_kept(s) - w_before) * self.closure.energy(s.delta) * s.area;
        }
        self.book_release(&mut out, held, s);
        out
    }

    /// A referenced pair stays active within its reach beyond touching (`ramp_reach`).
    #[inline]
    fn reach(&self, s: &SmoothJointState, ra: f64, rb: f64) -> f64 {
        if self.geometric && s.ref_lateral.is_finite() && !s.bonded {
            REACH * ra.min(rb)
        } else {
            0.0
        }
    }

    #[inline]
    fn central_forces(&self) -> bool {
        self.geometric
    }

    #[inline]
    fn open(&self, s: &mut SmoothJointState) {
        // Only reached for an unbonded joint whose discs have separated (large-strain mode): it
        // starts again as a new contact would, from its reference offset (0 in incremental mode).
        s.delta = -(s.offset as f64);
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
            if s.ref_lateral.is_finite() {
                // A referenced pair's force W A sigma(delta) along n_j changes with position by
                // A [W' sigma / reach + W k_t] at most (|d s / dx|, |d delta / dx| <= 1), with
                // W' <= 3/2 and sigma <= k delta: k A (1 + 1.5 delta / reach) (`REACH_STIFFNESS`).
                // The reach, REACH min(r_a, r_b), with the smaller radius taken as
                // A / (4 sj_rmul), half of what its section says with the joint's factor 1, so
                // that a factor up to 2 still errs on the stiff side.
                let reach = REACH * s.area / (4.0 * self.sj_rmul);
                let ratio = if reach > 0.0 {
                    (s.delta / reach).max(1.0)
                } else {
                    1.0
                };
                let k = (1.0 + REACH_STIFFNESS * ratio) * self.closure.max_tangent();
                return (k * s.area + ks, ks);
            }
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
