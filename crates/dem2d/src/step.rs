//! The time-step loop: neighbour-list rebuilds (Verlet criterion), the force pass, the fused
//! gather and integration, walls and servos, energy tallies and the blow-up guard.

use crate::contact::store::{Adjacency, ContactList, MergePart};
use crate::contact::{Law, Pair};
use crate::error::{Error, Result};
use crate::forces;
use crate::grid::Grid;
use crate::integrate::{integrate, store_resultants, StepParams};
use crate::par::{chunk_ranges, join, map_chunks2, map_items};
use crate::walls::Wall;
use crate::world::{TimeStep, World};

/// Steps between two energy-growth checks (each costs one pass over particles and contacts).
const ENERGY_CHECK: u64 = 256;
/// Energy growth, as a share of the energy turnover, that stops a run.
const ENERGY_GROWTH_LIMIT: f64 = 0.5;

/// A rayon pool owned by one world, rebuilt if the process forked since it was made (a forked
/// child inherits the pool's memory but not its threads: Dask and multiprocessing fork).
pub struct Pool {
    #[cfg(feature = "parallel")]
    pid: u32,
    #[cfg(feature = "parallel")]
    pool: rayon::ThreadPool,
}

impl World {
    /// Whether the parallel passes may use threads.
    fn parallel(&self) -> bool {
        cfg!(feature = "parallel") && self.threads() > 1
    }

    /// Run `f` on this world's thread pool when `cycle` has made one in this process, telling
    /// it that it may use threads; otherwise run it here with `false`. For read-only passes
    /// (measurements) whose results do not depend on the thread count.
    pub(crate) fn on_pool<R: Send>(&self, f: impl FnOnce(bool) -> R + Send) -> R {
        #[cfg(feature = "parallel")]
        if self.parallel() {
            if let Some(pool) = self.pool.as_ref().filter(|p| p.pid == std::process::id()) {
                return pool.pool.install(|| f(true));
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
            let pid = std::process::id();
            if self.pool.as_ref().map(|p| p.pid) != Some(pid) {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(self.threads())
                    .build()
                    .map_err(|e| Error::invalid("threads", e.to_string()))?;
                self.pool = Some(Pool { pid, pool });
            }
            let pool = self.pool.take().expect("pool was just created");
            // The other threads spin between the step's passes instead of sleeping (par.rs).
            let result = pool
                .pool
                .install(|| crate::par::with_pool_awake(|| self.run_steps(n)));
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

    fn check_energy_growth(&self, r0: &crate::output::EnergyReport) -> Result<()> {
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

    fn ensure_adjacency(&mut self) {
        if !self.adj.is_for(self.particles.len()) {
            self.adj = Adjacency::build(self.particles.len(), &self.pp, &self.pw, self.parallel());
        }
    }

    pub(crate) fn needs_rebuild(&self) -> bool {
        if self.dirty {
            return true;
        }
        let margin = self.margin();
        let max_disp = self.max_disp2.sqrt();
        let wall_disp = self
            .walls
            .iter()
            .zip(&self.wall_ref)
            .map(|(w, r)| {
                ((w.displacement[0] - r[0]).powi(2) + (w.displacement[1] - r[1]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
        // Two particles each moving margin/2 towards each other, or a particle and a wall
        // together closing the margin, could touch without being candidates.
        2.0 * max_disp >= margin || max_disp + wall_disp >= margin
    }

    /// Rebuild the candidate lists, carrying contact state over, and update the time step.
    pub(crate) fn rebuild(&mut self) -> Result<()> {
        if self.dirty {
            self.check_laws_assigned()?;
        }
        // The old rows are for the old lists; nothing below reads them, so they go first and
        // the peak (both lists at once, during the merge) does not hold them too.
        self.adj = Adjacency::default();
        let margin = self.margin();
        let p = &self.particles;
        let r_max = p.max_radius();
        let grid = Grid::build(p, 2.0 * r_max + margin);
        let n = p.len();
        // At least one range, so that the old list's spans cover it even with no particles.
        let ranges = chunk_ranges(n);
        // One reusable buffer per chunk: allocating fresh ones on the worker threads at every
        // rebuild makes the allocator's per-thread arenas hold on to ~20% more memory.
        let mut bufs = std::mem::take(&mut self.pair_bufs);
        bufs.resize_with(ranges.len(), Vec::new);
        // Each range's new pairs are merged with the old contacts of the same bodies a; what
        // each range keeps is counted here, while its pairs are in cache, so that the merge
        // can write every range's contacts straight into place.
        let spans = self.pp.spans(&ranges);
        let (old, laws) = (&self.pp, &self.laws);
        let work: Vec<_> = bufs.into_iter().zip(ranges).zip(spans).collect();
        let found = map_items(work, self.parallel(), |((mut v, r), span)| {
            v.clear();
            grid.pairs_for(p, margin, r, &mut v);
            let len = old.merged_len(span.clone(), &v, laws);
            (v, span, len)
        });
        let parts = found.iter().map(|(v, span, len)| MergePart {
            new: v,
            old: span.clone(),
            len: *len,
        });

        let mut new_pw = Vec::new();
        let mut cand = Vec::new();
        for (wi, wall) in self.walls.iter().enumerate() {
            cand.clear();
            grid.wall_candidates(wall, p, margin, r_max, &mut cand);
            new_pw.extend(cand.iter().map(|&b| [wi as u32, b]));
        }
        let (assign, joints) = (&self.assign, &self.joints);
        self.pp
            .merge_parts(parts.collect(), laws, self.parallel(), |[a, b]| {
                let (a, b) = (a as usize, b as usize);
                // Joint-side checking first: a pair split by a joint is a smooth joint, whatever
                // the group table says (a bit test per new pair; the force pass is untouched).
                if let Some((l, nj, scale)) = joints.across(p, a, b) {
                    let pair = Pair::Particles {
                        ra: p.r[a],
                        rb: p.r[b],
                    };
                    return (l, laws[l as usize].new_joint_state(pair, nj, scale));
                }
                let l = assign
                    .law_for(p.group[a], p.group[b])
                    .expect("check_laws_assigned ran when the groups last changed");
                (
                    l,
                    laws[l as usize].new_state(Pair::Particles {
                        ra: p.r[a],
                        rb: p.r[b],
                    }),
                )
            });
        // The wall list is short (the particles along the walls): one part, merged here.
        let walls = &self.walls;
        let all = 0..self.pw.len();
        let part = MergePart {
            len: self.pw.merged_len(all.clone(), &new_pw, laws),
            new: &new_pw,
            old: all,
        };
        self.pw.merge_parts(vec![part], laws, false, |[w, b]| {
            let l = walls[w as usize].law;
            (
                l,
                laws[l as usize].new_state(Pair::Wall { r: p.r[b as usize] }),
            )
        });
        let bufs = found.into_iter().map(|(v, _, _)| v).collect();
        self.pair_bufs = bufs;

        let p = &mut self.particles;
        p.x_ref.copy_from_slice(&p.x);
        p.y_ref.copy_from_slice(&p.y);
        for (r, w) in self.wall_ref.iter_mut().zip(&self.walls) {
            *r = w.displacement;
        }
        self.max_disp2 = 0.0;
        self.dirty = false;
        self.rebuilds += 1;
        self.adj = Adjacency::build(self.particles.len(), &self.pp, &self.pw, self.parallel());
        self.update_timestep();
        Ok(())
    }

    /// Every pair of groups present must have a law before anything is built, so that a missing
    /// assignment is reported at once rather than when two such particles first meet.
    fn check_laws_assigned(&self) -> Result<()> {
        let mut groups = self.particles.group.clone();
        groups.sort_unstable();
        groups.dedup();
        for (i, &ga) in groups.iter().enumerate() {
            for &gb in &groups[i..] {
                if self.assign.law_for(ga, gb).is_none() {
                    return Err(Error::invalid(
                        "contact laws",
                        format!("no law for contacts between groups {ga} and {gb}: set a default law or assign one"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The time step for the current candidate contacts (docs/models/linear.md): dt = safety *
    /// min over particles of min(sqrt(m / k_t), sqrt(I / k_r)). Under density scaling the
    /// inertial masses are set so that this is 1. Both go over the particles in chunks, on
    /// the threads when they may: each particle's sums are its own, and a minimum is the same
    /// in any order.
    fn update_timestep(&mut self) {
        let safety = match self.params.timestep {
            TimeStep::Fixed(dt) => {
                self.dt = dt;
                return;
            }
            TimeStep::Auto { safety } => safety,
        };
        let par = self.parallel();
        let p = &mut self.particles;
        let k = Stiffness {
            adj: &self.adj,
            pp: &self.pp,
            pw: &self.pw,
            laws: &self.laws,
            r: &p.r,
        };
        if self.params.density_scaling {
            // sqrt(m' / k_t) * safety = 1  =>  m' = k_t / safety^2 (and likewise I').
            map_chunks2(&mut p.inv_m, &mut p.inv_i, par, |start, inv_m, inv_i| {
                for (j, (im, ii)) in inv_m.iter_mut().zip(inv_i).enumerate() {
                    let (kt, kr) = k.of(start + j);
                    if kt > 0.0 {
                        *im = safety * safety / kt;
                        *ii = safety * safety / kr.max(f64::MIN_POSITIVE);
                    }
                }
            });
            self.dt = 1.0;
            return;
        }
        let (inv_m, inv_i) = (&p.inv_m, &p.inv_i);
        let mins = map_items(chunk_ranges(p.len()), par, |r| {
            let mut dt = f64::INFINITY;
            for i in r {
                let (kt, kr) = k.of(i);
                if kt > 0.0 {
                    dt = dt.min((1.0 / (inv_m[i] * kt)).sqrt());
                }
                if kr > 0.0 {
                    dt = dt.min((1.0 / (inv_i[i] * kr)).sqrt());
                }
            }
            dt
        });
        let mut dt = mins.into_iter().fold(f64::INFINITY, f64::min);
        if !dt.is_finite() {
            // Nothing near anything yet: use the stiffest law on the lightest particle, as if
            // it had one contact, so the first contacts to form are integrated stably.
            let (r, m) = (
                p.min_radius(),
                p.m.iter().copied().fold(f64::INFINITY, f64::min),
            );
            let k = self
                .laws
                .iter()
                .map(|l| {
                    l.stiffness(&l.new_state(Pair::Particles { ra: r, rb: r }))
                        .0
                })
                .fold(0.0, f64::max);
            dt = if k > 0.0 { (m / k).sqrt() } else { 1e-6 };
        }
        self.dt = safety * dt;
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
        // The smooth joint's mobilised start: each such law's mean mobilisation for the next pass
        // (returns at once when no law has it on).
        self.update_mobilisation();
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

/// What a particle's stiffness sums read: its candidate contacts, their laws and its radius.
struct Stiffness<'a> {
    adj: &'a Adjacency,
    pp: &'a ContactList,
    pw: &'a ContactList,
    laws: &'a [Law],
    r: &'a [f64],
}

impl Stiffness<'_> {
    /// Particle i's translational and rotational stiffness sums over its candidate contacts,
    /// in its adjacency order (particle pairs, then walls).
    fn of(&self, i: usize) -> (f64, f64) {
        let r = self.r[i];
        let pp = self.adj.pp.of(i).iter().map(|&e| (self.pp, e as usize / 2));
        let pw = self.adj.pw.of(i).iter().map(|&e| (self.pw, e as usize / 2));
        let (mut kt, mut kr) = (0.0, 0.0);
        for (list, c) in pp.chain(pw) {
            let law = &self.laws[list.law[c] as usize];
            let (k, ks) = law.stiffness(&list.state[c]);
            kt += k;
            kr += ks * r * r + law.rotational_stiffness(&list.state[c]);
        }
        (kt, kr)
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
