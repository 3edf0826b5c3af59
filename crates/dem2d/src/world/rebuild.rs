//! Neighbour-list rebuilds: the Verlet criterion, the rebuild that carries contact state over
//! and gives new contacts their laws (joint sides first, then the group table), and the time
//! step that follows from the new candidate contacts.

use super::params::TimeStep;
use super::World;
use crate::contact::adjacency::Adjacency;
use crate::contact::store::{ContactList, MergePart};
use crate::contact::{Law, Pair};
use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::par::{chunk_ranges, map_chunks2, map_items};

impl World {
    pub(super) fn ensure_adjacency(&mut self) {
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
                if let Some(x) = joints.across(p, a, b) {
                    let pair = Pair::Particles {
                        ra: p.r[a],
                        rb: p.r[b],
                    };
                    return (
                        x.law,
                        laws[x.law as usize].new_joint_state(pair, x.nj, x.scale, x.reference),
                    );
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
