//! The time-step loop: the force pass, the fused gather and integration, walls and servos,
//! energy tallies and the blow-up guard; the neighbour-list rebuilds it calls are in
//! `rebuild.rs`.

use super::tally::EnergyReport;
use super::World;
use crate::contact::store::ContactList;
use crate::contact::Law;
use crate::error::{Error, Result};
use crate::forces;
use crate::integrate::{integrate, store_resultants, StepParams};
use crate::par::join;
use crate::walls::Wall;

/// Steps between two energy-growth checks (each costs one pass over particles and contacts).
const ENERGY_CHECK: u64 = 256;
/// Energy growth, as a share of the energy turnover, that stops a run.
const ENERGY_GROWTH_LIMIT: f64 = 0.5;

impl World {
    /// Whether the parallel passes may use threads.
    pub(super) fn parallel(&self) -> bool {
        cfg!(feature = "parallel") && self.threads() > 1
    }

    /// Run `f` on this world's thread pool when `cycle` has made one in this process, telling
    /// it that it may use threads; otherwise run it here with `false`. For read-only passes
    /// (measurements) whose results do not depend on the thread count.
    pub(crate) fn on_pool<R: Send>(&self, f: impl FnOnce(bool) -> R + Send) -> R {
        #[cfg(feature = "parallel")]
        if self.parallel() {
            if let Some(pool) = self.pool.as_ref().filter(|p| p.made_here()) {
                return pool.install(|| f(true));
            }
        }
        f(false)
    }

    pub(crate) fn margin(&self) -> f64 {
        self.params
            .margin
            .unwrap_or_else(|| 0.2 * self.particles.min_radius().min(1e300))
    }

    /// Run `n` steps. Returns an error (and stops) if the blow-up guard trips; the world is then
    /// left at the step that failed, for inspection.
    pub fn cycle(&mut self, n: u64) -> Result<()> {
        if self.particles.is_empty() {
            return Err(Error::invalid("world", "no particles to cycle"));
        }
        let p = &self.particles;
        self.applied_loads = p.ax.iter().chain(&p.ay).chain(&p.am).any(|&v| v != 0.0);
        #[cfg(feature = "parallel")]
        if self.parallel() {
            if !self.pool.as_ref().is_some_and(|p| p.made_here()) {
                self.pool = Some(crate::par::Pool::new(self.threads())?);
            }
            let pool = self.pool.take().expect("pool was just created");
            // The other threads spin between the step's passes instead of sleeping (par.rs).
            let result = pool.install(|| crate::par::with_pool_awake(|| self.run_steps(n)));
            self.pool = Some(pool);
            return result;
        }
        self.run_steps(n)
    }

    fn run_steps(&mut self, n: u64) -> Result<()> {
        // Here rather than in `cycle`, so that its parallel part runs on this world's pool.
        self.ensure_adjacency();
        // Energy-growth guard: every ENERGY_CHECK steps the energy books are compared with the
        // state at the start of this call. Energy appearing with no work to account for it is
        // the mark of an integration instability that the overlap guard cannot see (e.g. a
        // tangential or rotational mode above its stability limit, where overlaps stay small).
        // Short calls (a Python loop of cycle(1)) are not checked: each would pay for a
        // reference it never uses. The reference is taken after the first step, once every
        // contact's stored force matches the current overlaps (before a world's first step
        // they are still zero, and the strain energy with them).
        let mut reference = None;
        for k in 1..=n {
            // Only the last step stores the particles' resultants; a step that fails leaves
            // those of its own force pass, for inspection.
            if let Err(e) = self.step_once(k == n) {
                self.store_resultants();
                return Err(e);
            }
            if k == 1 && n >= ENERGY_CHECK {
                reference = Some(self.energy_report());
            } else if k % ENERGY_CHECK == 0 {
                if let Some(r0) = &reference {
                    self.check_energy_growth(r0)?;
                }
            }
        }
        Ok(())
    }

    fn check_energy_growth(&self, r0: &EnergyReport) -> Result<()> {
        let r = self.energy_report();
        let growth = r.balance() - r0.balance();
        // What moved through the books since the reference: a growth that is a sizeable share
        // of it cannot be bookkeeping error (which stays at ~1% of it; see the energy tests).
        let turnover = r0.kinetic
            + r0.strain
            + (r.boundary - r0.boundary).abs()
            + (r.body - r0.body).abs()
            + (r.supplied - r0.supplied).abs()
            + (r.friction - r0.friction)
            + (r.damping - r0.damping)
            + (r.dashpot - r0.dashpot);
        // A NaN growth (non-finite energies) counts as growth too.
        let limit = ENERGY_GROWTH_LIMIT * turnover.max(f64::MIN_POSITIVE);
        if growth > limit || growth.is_nan() {
            return Err(self.unstable(
                format!(
                    "the energy grew by {growth:.3e} J/m without work to account for it \
                     (kinetic {:.3e}, strain {:.3e})",
                    r.kinetic, r.strain
                ),
                "a time step above the stability limit of some mode (lower the safety factor or \
                 the fixed time step; a very large shear stiffness is the usual culprit)",
            ));
        }
        Ok(())
    }

    fn step_params(&self, store_forces: bool) -> StepParams {
        StepParams {
            dt: self.dt,
            local_damping: self.params.local_damping,
            gravity: self.params.gravity,
            applied: self.applied_loads,
            store_forces,
        }
    }

    /// The particles' resultant forces and moments from the last force pass's outputs.
    fn store_resultants(&mut self) {
        if self.adj.is_for(self.particles.len()) {
            let sp = self.step_params(true);
            store_resultants(
                &mut self.particles,
                &self.adj,
                &self.pp.out,
                &self.pw.out,
                sp,
            );
        }
    }

    fn step_once(&mut self, store_forces: bool) -> Result<()> {
        if self.needs_rebuild() {
            self.rebuild()?;
        }
        let dt = self.dt;
        let par = self.parallel();
        let guard = self.params.guard_overlap;
        let (pp, pw, p, laws, walls) = (
            &mut self.pp,
            &mut self.pw,
            &self.particles,
            &self.laws,
            &self.walls,
        );
        let (s1, s2) = join(
            par,
            || forces::particle_pairs(pp, p, laws, dt, guard, par),
            || forces::particle_walls(pw, p, walls, laws, dt, guard, par),
        );
        self.active = [s1.active, s2.active];
        // The laws' own work on the pass's results (the smooth joint's mobilised start: its mean
        // mobilisation for the next pass); one look at each law when none has any.
        self.after_force_pass();
        self.log_cracks(&s1.failures);
        if s1.max_overlap_ratio > guard {
            let [a, b] = self.pp.ids[s1.worst_contact];
            return Err(self.unstable(
                format!(
                    "particles {a} and {b} overlap by {:.3} of the smaller radius",
                    s1.max_overlap_ratio
                ),
                "the time step is too large for the contact stiffness, or the loading is too fast",
            ));
        }
        if s2.max_overlap_ratio > guard {
            let [w, b] = self.pw.ids[s2.worst_contact];
            return Err(self.unstable(
                format!(
                    "particle {b} overlaps wall {w} by {:.3} of its radius",
                    s2.max_overlap_ratio
                ),
                "the wall moves too fast or its stiffness is too low for the load",
            ));
        }

        // The wall reactions do not depend on the integration (nor it on them).
        let sp = self.step_params(store_forces);
        let (walls, laws, pw) = (&mut self.walls, &self.laws, &self.pw);
        let (si, ()) = join(
            par,
            || {
                let (pp, pw) = (&self.pp.out, &self.pw.out);
                integrate(&mut self.particles, &self.adj, pp, pw, sp, par)
            },
            || wall_reactions(walls, pw, laws),
        );
        if let Some(i) = si.nonfinite {
            return Err(self.unstable(
                format!("particle {i} has a non-finite velocity"),
                "a NaN or infinite input (force, velocity, stiffness) or a time step far too large",
            ));
        }
        self.max_disp2 = si.max_disp2;

        for s in &mut self.servos {
            s.update(&mut self.walls, dt);
        }
        let mut boundary = 0.0;
        for (c, id) in self.pw.ids.iter().enumerate() {
            let v = self.walls[id[0] as usize].velocity;
            let f = self.pw.out[c].f; // force on the particle
            boundary += (f[0] * v[0] + f[1] * v[1]) * dt;
        }
        for w in &mut self.walls {
            let v = w.velocity;
            w.translate(v[0] * dt, v[1] * dt);
        }
        for s in &mut self.servos {
            s.advance(dt);
        }

        let e = &mut self.energy;
        e.friction += s1.friction + s2.friction;
        e.dashpot += s1.dashpot + s2.dashpot;
        e.supplied += s1.supplied + s2.supplied;
        e.damping -= si.damping_work;
        e.body += si.body_work;
        e.boundary += boundary + si.constraint_work;
        self.time += dt;
        self.step += 1;
        Ok(())
    }

    fn unstable(&self, detail: String, cause: &str) -> Error {
        Error::Unstable {
            step: self.step,
            detail,
            cause: cause.to_string(),
        }
    }
}

/// Each wall's reaction force and the stiffness of its active contacts, summed in the fixed
/// order of the wall contact list.
fn wall_reactions(walls: &mut [Wall], pw: &ContactList, laws: &[Law]) {
    for w in walls.iter_mut() {
        w.force = [0.0, 0.0];
        w.stiffness_sum = 0.0;
    }
    for (c, id) in pw.ids.iter().enumerate() {
        let w = &mut walls[id[0] as usize];
        let o = pw.out[c].half(0); // the wall's half: reaction on the wall
        w.force[0] += o.f[0];
        w.force[1] += o.f[1];
        let law: &Law = &laws[pw.law[c] as usize];
        let st = &pw.state[c];
        if law.active(st) {
            let (kt, ks) = law.stiffness(st);
            w.stiffness_sum += kt - ks;
        }
    }
}
