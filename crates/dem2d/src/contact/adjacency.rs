//! Which half-contacts act on each particle, as compressed sparse rows built from the contact
//! lists, and the gather that sums them per particle in a fixed order.

use crate::contact::store::{ContactList, ContactOut};
use crate::par::{filled, map_chunks2};

/// Per-particle lists of the half-contacts that act on it (compressed sparse rows), so that
/// forces are gathered per particle in a fixed order: no atomics, the same sums for any
/// thread count. `pp` entries are half-contact numbers `2 c + side` of the particle-pair list
/// (side 0 for body a, 1 for body b); `pw` entries those of the particle-wall list (always
/// side 1, the particle).
///
/// In a list sorted by (a, b) with a < b, particle i's row is its side-b halves (contacts
/// with a < i) followed by its side-a halves (a = i). The gather sums rows that fit the heads
/// below as four side-b halves, added, then four side-a halves, subtracted (the same sum: x +
/// (-f) is x - f in IEEE arithmetic), so that it needs no per-entry sign.
#[derive(Clone, Debug, Default)]
pub struct Adjacency {
    pub pp: Csr,
    pub pw: Csr,
    /// Each `pp` row's side-b then side-a halves as contact numbers, [`HALF_ROW`] of each,
    /// padded with [`PAD`]: the gather sums a fixed number of halves per particle, so its loop
    /// has no data-dependent exit to mispredict (callgrind's branch model put 0.9
    /// mispredictions per particle-step there, about 60% of the step's). A row with more than
    /// [`HALF_ROW`] halves of a side has an empty head and is summed entry by entry.
    pp_head: Vec<[u32; 2 * HALF_ROW]>,
    /// Where each `pp` row's entry-by-entry part starts: the row's end if the head holds it,
    /// its start if not.
    pp_rest: Vec<u32>,
}

/// Halves of each side summed per particle without a loop exit. Rows with more (a few per
/// cent of a dense packing's) are summed by a second, variable loop.
pub const HALF_ROW: usize = 4;

/// Padding contact number of a head: past any real contact ([`Csr::build`] keeps half-contact
/// numbers below 2^32 - 1, so contacts below 2^31 - 1), it reads one of the neutral outputs,
/// whose addition ([`PAD_B`]: -0.0) or subtraction ([`PAD_A`]: +0.0) leaves every sum
/// exactly as it was, -0.0 included.
const PAD: u32 = u32::MAX >> 1;

const PAD_B: ContactOut = ContactOut {
    f: [-0.0, -0.0],
    m: [-0.0, -0.0],
};

const PAD_A: ContactOut = ContactOut {
    f: [0.0, 0.0],
    m: [-0.0, -0.0],
};

/// Rows of half-contact indices. Only [`Csr::build`] makes one, which guarantees what the
/// unchecked reads of [`Gather`] rely on: `start` has one more entry than there are rows,
/// never decreases and ends at `entries.len()`, and every entry is below `halves`.
#[derive(Clone, Debug, Default)]
pub struct Csr {
    start: Vec<u32>,
    entries: Vec<u32>,
    /// Number of half-contact slots (twice the contacts) of the list it was built from.
    halves: usize,
}

impl Csr {
    /// Rows for `n` particles from (particle, entry) pairs given in the order they must be summed.
    fn build(n: usize, halves: usize, items: impl Iterator<Item = (u32, u32)> + Clone) -> Csr {
        // Real entries stay below u32::MAX, so contact numbers below PAD.
        assert!(
            halves < u32::MAX as usize,
            "too many contacts for u32 half-contact indices"
        );
        let mut start = vec![0u32; n + 1];
        for (p, _) in items.clone() {
            start[p as usize + 1] += 1;
        }
        for p in 0..n {
            start[p + 1] += start[p];
        }
        let mut fill = start.clone();
        let mut entries = vec![0u32; start[n] as usize];
        for (p, e) in items {
            assert!((e as usize) < halves, "half-contact index out of range");
            let slot = &mut fill[p as usize];
            entries[*slot as usize] = e;
            *slot += 1;
        }
        Csr {
            start,
            entries,
            halves,
        }
    }

    #[inline]
    pub fn of(&self, p: usize) -> &[u32] {
        &self.entries[self.start[p] as usize..self.start[p + 1] as usize]
    }
}

impl Adjacency {
    /// The rows of the lists `pp` and `pw`. The rows are a transposition of the lists, done
    /// in one serial pass; the heads are filled by chunks of particles, on the threads when
    /// `parallel` (each particle's head is its own).
    pub fn build(
        n_particles: usize,
        pp: &ContactList,
        pw: &ContactList,
        parallel: bool,
    ) -> Adjacency {
        let pp_items = pp.ids.iter().enumerate().flat_map(|(c, id)| {
            let c = c as u32;
            [(id[0], 2 * c), (id[1], 2 * c + 1)]
        });
        let pw_items = pw
            .ids
            .iter()
            .enumerate()
            .map(|(c, id)| (id[1], 2 * c as u32 + 1));
        let pp = Csr::build(n_particles, 2 * pp.len(), pp_items);
        let mut pp_head = filled([PAD; 2 * HALF_ROW], n_particles, parallel);
        let mut pp_rest = vec![0u32; n_particles];
        map_chunks2(
            &mut pp_head,
            &mut pp_rest,
            parallel,
            |start, heads, rests| {
                for (k, (head, rest)) in heads.iter_mut().zip(rests).enumerate() {
                    *rest = fill_head(&pp, start + k, head);
                }
            },
        );
        Adjacency {
            pp,
            pw: Csr::build(n_particles, 2 * pw.len(), pw_items),
            pp_head,
            pp_rest,
        }
    }

    pub fn is_for(&self, n_particles: usize) -> bool {
        self.pp.start.len() == n_particles + 1
            && self.pw.start.len() == n_particles + 1
            && self.pp_rest.len() == n_particles
    }

    /// The gather over these rows from the outputs of the lists they were built from.
    /// Panics if the outputs are not those lists' (an engine bug, not an input error): that
    /// one check is what makes every read in [`Gather::sum`] safe without its own.
    pub fn gather<'a>(&'a self, pp: &'a [ContactOut], pw: &'a [ContactOut]) -> Gather<'a> {
        assert!(
            2 * pp.len() == self.pp.halves && 2 * pw.len() == self.pw.halves,
            "adjacency built for other contact lists"
        );
        assert_eq!(self.pp.start.len(), self.pw.start.len());
        assert_eq!(self.pp_rest.len() + 1, self.pp.start.len());
        Gather { adj: self, pp, pw }
    }
}

/// Fill particle i's head from its row of `pp` if the head can hold the row, and return where
/// the row's entry-by-entry part starts: the row's end if the head holds it, its start if not.
fn fill_head(pp: &Csr, i: usize, head: &mut [u32; 2 * HALF_ROW]) -> u32 {
    let row = pp.of(i);
    let nb = row.iter().take_while(|&&e| e & 1 == 1).count();
    let (b, a) = row.split_at(nb);
    // Side b then side a, each short enough: the head sums it all. (A row with a side-b half
    // after a side-a one, which a sorted list never has, is summed entry by entry too.)
    if b.len() <= HALF_ROW && a.len() <= HALF_ROW && a.iter().all(|&e| e & 1 == 0) {
        for (slot, &e) in head.iter_mut().zip(b) {
            *slot = e >> 1;
        }
        for (slot, &e) in head[HALF_ROW..].iter_mut().zip(a) {
            *slot = e >> 1;
        }
        pp.start[i + 1]
    } else {
        pp.start[i]
    }
}

/// Per-particle sums of half-contact outputs, in the fixed row order.
pub struct Gather<'a> {
    adj: &'a Adjacency,
    pp: &'a [ContactOut],
    pw: &'a [ContactOut],
}

impl Gather<'_> {
    /// Number of particles (rows).
    pub fn rows(&self) -> usize {
        self.adj.pp.start.len().saturating_sub(1)
    }

    /// `acc` plus the forces and moments of particle `i`'s half-contacts: its particle pairs in
    /// row order, then its walls.
    #[inline(always)]
    pub fn sum(&self, i: usize, mut acc: [f64; 3]) -> [f64; 3] {
        // Selects, not branches: padding reads a neutral output.
        let head = &self.adj.pp_head[i];
        for &c in &head[..HALF_ROW] {
            let o = self.pp.get(c as usize).unwrap_or(&PAD_B);
            acc[0] += o.f[0];
            acc[1] += o.f[1];
            acc[2] += o.m[1];
        }
        for &c in &head[HALF_ROW..] {
            let o = self.pp.get(c as usize).unwrap_or(&PAD_A);
            acc[0] -= o.f[0];
            acc[1] -= o.f[1];
            acc[2] += o.m[0];
        }
        assert!(i < self.rows());
        // Half-contact `e` is side `e & 1` of contact `e >> 1`; side a's force is the stored
        // one negated (exactly, as the laws stored it before the outputs were shared).
        let add = |acc: &mut [f64; 3], o: &ContactOut, e: u32| {
            let side = (e & 1) as usize;
            let f = if side == 0 { [-o.f[0], -o.f[1]] } else { o.f };
            acc[0] += f[0];
            acc[1] += f[1];
            acc[2] += o.m[side];
        };
        let adj = self.adj;
        // SAFETY: i < rows, so pp_rest[i] (gather checked its length), start[i] and
        // start[i + 1] exist; pp_rest[i] is start[i] or start[i + 1] of the same row; rows
        // span entries and entries index below `halves` = 2 outs.len(), which `gather`
        // checked (Csr::build), so e >> 1 < outs.len().
        unsafe {
            let rows = [
                (*adj.pp_rest.get_unchecked(i), &adj.pp, self.pp),
                (*adj.pw.start.get_unchecked(i), &adj.pw, self.pw),
            ];
            for (s, csr, outs) in rows {
                let e = *csr.start.get_unchecked(i + 1) as usize;
                for j in s as usize..e {
                    let h = *csr.entries.get_unchecked(j);
                    add(&mut acc, outs.get_unchecked((h >> 1) as usize), h);
                }
            }
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::store::tests::list;
    use crate::contact::store::Half;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// The gather must give, bit for bit, the plain sum of each particle's halves in row
    /// order (its particle pairs in list order, then its walls), side a's force being the
    /// stored one negated, for rows its heads hold and rows they do not; and its padding must
    /// leave a -0.0 sum -0.0 (a +0.0 added, or a -0.0 subtracted, would turn it into +0.0).
    #[test]
    fn gather_is_the_plain_sum_of_the_halves() {
        let n = 60u32;
        let mut rng = Pcg64::seed_from_u64(7);
        let mut pairs: Vec<[u32; 2]> = (0..90)
            .map(|_| {
                let a = rng.random_range(0..n - 10);
                [a, a + rng.random_range(1..10)]
            })
            .collect();
        // Particle 0 gets more side-a halves than a head holds, particle 45 more side-b
        // ones; particle n - 1 none at all.
        pairs.extend((1..12).map(|b| [0, b]));
        pairs.extend((38..45).map(|a| [a, 45]));
        pairs.retain(|p| p[1] != n - 1);
        pairs.sort_unstable();
        pairs.dedup();
        let walls: Vec<[u32; 2]> = (0..n - 1).step_by(4).map(|b| [b % 3, b]).collect();
        let (pp, pw) = (list(pairs, &mut rng), list(walls, &mut rng));
        let adj = Adjacency::build(n as usize, &pp, &pw, false);
        // Both kinds of rows are there: summed by the head, and entry by entry.
        let by_head = (0..n as usize).filter(|&i| adj.pp_rest[i] == adj.pp.start[i + 1]);
        assert!(by_head.count() > n as usize / 2);
        for i in [0, 45] {
            assert!(adj.pp_rest[i] == adj.pp.start[i] && !adj.pp.of(i).is_empty());
        }
        let g = adj.gather(&pp.out, &pw.out);
        for i in 0..n {
            for start in [0.0, -0.0] {
                let mut want = [start; 3];
                let mut add = |h: Half| {
                    want[0] += h.f[0];
                    want[1] += h.f[1];
                    want[2] += h.m;
                };
                for (c, id) in pp.ids.iter().enumerate() {
                    for (side, &body) in id.iter().enumerate() {
                        if body == i {
                            add(pp.out[c].half(side));
                        }
                    }
                }
                for (c, id) in pw.ids.iter().enumerate() {
                    if id[1] == i {
                        add(pw.out[c].half(1));
                    }
                }
                let got = g.sum(i as usize, [start; 3]);
                assert_eq!(
                    got.map(f64::to_bits),
                    want.map(f64::to_bits),
                    "particle {i}"
                );
            }
        }
        let empty = g.sum(n as usize - 1, [-0.0; 3]);
        assert!(empty.iter().all(|x| x.to_bits() == (-0.0f64).to_bits()));
    }
}
