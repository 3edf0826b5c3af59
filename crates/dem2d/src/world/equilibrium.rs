//! Quasi-static steering without round trips to the caller: the equilibrium ratio, cycling
//! until it is met, and per-disc contact counts. The genesis settles hundreds of times; each
//! look from Python used to build every contact's arrays, so the checks live here.

use super::World;
use crate::error::{Error, Result};

impl World {
    /// Mean unbalanced force over the discs / mean normal force over the active contacts, wall
    /// contacts included (PFC's "ratio average"). With no contact force at all the packing is
    /// at rest only if nothing moves: 0 when every disc is still, else infinity. Serial sums in
    /// index order, so the value is the same for any number of threads.
    pub fn equilibrium_ratio(&self) -> f64 {
        let p = &self.particles;
        let n = p.len();
        if n == 0 {
            return 0.0;
        }
        let unbalanced = (0..n).map(|i| p.fx[i].hypot(p.fy[i])).sum::<f64>() / n as f64;
        let (mut sum, mut count) = (0.0, 0usize);
        for list in [&self.pp, &self.pw] {
            for c in 0..list.len() {
                let law = &self.laws[list.law[c] as usize];
                let st = &list.state[c];
                if law.active(st) {
                    sum += law.normal_shear(st).0.abs();
                    count += 1;
                }
            }
        }
        if sum > 0.0 {
            return unbalanced / (sum / count as f64);
        }
        let moving = p.vx.iter().chain(&p.vy).any(|&v| v != 0.0);
        if moving {
            f64::INFINITY
        } else {
            0.0
        }
    }

    /// Cycle until the equilibrium ratio is below `ratio`, looking every `check` steps, after
    /// at least `min_steps` and at most `max_steps` steps. Returns (steps run, last ratio).
    pub fn cycle_until(
        &mut self,
        max_steps: u64,
        ratio: f64,
        check: u64,
        min_steps: u64,
    ) -> Result<(u64, f64)> {
        if !(ratio.is_finite() && ratio > 0.0) {
            return Err(Error::invalid(
                "ratio",
                format!("{ratio} must be finite and > 0"),
            ));
        }
        if check == 0 || max_steps == 0 {
            return Err(Error::invalid(
                "check, max_steps",
                "must be at least 1 step",
            ));
        }
        let mut done = 0;
        loop {
            let n = check.min(max_steps - done);
            self.cycle(n)?;
            done += n;
            let q = self.equilibrium_ratio();
            if (q < ratio && done >= min_steps) || done >= max_steps {
                return Ok((done, q));
            }
        }
    }

    /// Active contacts per disc: (with other discs, with walls).
    pub fn contact_counts(&self) -> (Vec<u32>, Vec<u32>) {
        let n = self.particles.len();
        let (mut pp, mut pw) = (vec![0u32; n], vec![0u32; n]);
        for (list, walls) in [(&self.pp, false), (&self.pw, true)] {
            for c in 0..list.len() {
                if !self.laws[list.law[c] as usize].active(&list.state[c]) {
                    continue;
                }
                let [a, b] = list.ids[c];
                if walls {
                    pw[b as usize] += 1;
                } else {
                    pp[a as usize] += 1;
                    pp[b as usize] += 1;
                }
            }
        }
        (pp, pw)
    }

    /// Local damping coefficient for the next steps (0 <= alpha < 1).
    pub fn set_local_damping(&mut self, alpha: f64) -> Result<()> {
        let mut params = self.params.clone();
        params.local_damping = alpha;
        self.set_params(params)
    }

    /// Switch density scaling (dt = 1, masses from the stiffness) on or off; off restores the
    /// true masses.
    pub fn set_density_scaling(&mut self, on: bool) -> Result<()> {
        let mut params = self.params.clone();
        params.density_scaling = on;
        self.set_params(params)
    }
}
