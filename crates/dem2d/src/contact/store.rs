//! Persistent contact lists. A list holds every candidate pair found by the broad phase (bodies
//! within the Verlet margin), touching or not, sorted by (a, b). Each entry carries its law and
//! state; when the list is rebuilt, the state of pairs that are still candidates is carried over
//! by a merge of the two sorted lists, and persistent (bonded) contacts are kept even when their
//! bodies have moved apart.

use serde::{Deserialize, Serialize};

use crate::contact::{ContactState, Law};

/// What one contact does to one of its bodies this step: force (N/m) and moment (N m/m),
/// lever arm included.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Half {
    pub f: [f64; 2],
    pub m: f64,
}

/// Force output of one contact for the step: `[on body a, on body b]`. Storing both halves
/// (rather than one force and a sign) lets the per-particle gather be a branch-free sum over
/// half-contact indices `2 c + side`.
pub type ContactOut = [Half; 2];

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ContactList {
    /// Body indices (a, b): particle-particle lists have a < b; particle-wall lists have
    /// a = wall index, b = particle index.
    pub ids: Vec<[u32; 2]>,
    pub law: Vec<u16>,
    pub state: Vec<ContactState>,
    pub out: Vec<ContactOut>,
}

impl ContactList {
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// Replace the list by the sorted candidate pairs `new_ids` (`new_len` of them), carrying over the state of
    /// pairs already present and creating state for new ones with `create`. Persistent
    /// contacts of the old list that are no longer candidates are kept.
    pub fn merge(
        &mut self,
        new_ids: impl Iterator<Item = [u32; 2]>,
        new_len: usize,
        laws: &[Law],
        mut create: impl FnMut([u32; 2]) -> (u16, ContactState),
    ) {
        let old = std::mem::take(self);
        // Outputs are rewritten by the next force pass before anything reads them: the old ones
        // are freed here and the new list starts zeroed, so the merge's peak holds one copy.
        let cap = new_len + old.len() / 8;
        let mut new_ids = new_ids.peekable();
        drop(old.out);
        let mut next = ContactList {
            ids: Vec::with_capacity(cap),
            law: Vec::with_capacity(cap),
            state: Vec::with_capacity(cap),
            out: Vec::new(),
        };
        // Consume the old list in order, moving states (a bond's box moves, it is not copied).
        let mut old_items = old.ids.into_iter().zip(old.law).zip(old.state).peekable();
        loop {
            let next_old = old_items.peek().map(|((id, _), _)| *id);
            let next_new = new_ids.peek().copied();
            let (take_old, take_new) = match (next_old, next_new) {
                (None, None) => break,
                (Some(o), Some(n)) => (o <= n, o >= n),
                (Some(_), None) => (true, false),
                (None, Some(_)) => (false, true),
            };
            if take_old {
                let ((id, law), state) = old_items.next().expect("peeked");
                // A pair that is no longer a candidate survives only if it is persistent.
                if take_new || laws[law as usize].persistent(&state) {
                    next.push(id, law, state);
                }
            } else if let Some(n) = next_new {
                let (law, state) = create(n);
                next.push(n, law, state);
            }
            if take_new {
                new_ids.next();
            }
        }
        next.out = vec![[Half::default(); 2]; next.ids.len()];
        *self = next;
    }

    /// Keep the contacts whose body a maps to `Some(new_a)`, renumbering it; the order (and so
    /// the sortedness, for an order-preserving map) is unchanged.
    pub fn retain_remap_a(&mut self, map: impl Fn(u32) -> Option<u32>) {
        let old = std::mem::take(self);
        for (((id, law), state), out) in
            old.ids.into_iter().zip(old.law).zip(old.state).zip(old.out)
        {
            if let Some(a) = map(id[0]) {
                self.push([a, id[1]], law, state);
                self.out.push(out);
            }
        }
    }

    fn push(&mut self, id: [u32; 2], law: u16, state: ContactState) {
        self.ids.push(id);
        self.law.push(law);
        self.state.push(state);
    }
}

/// Per-particle lists of the half-contacts that act on it (compressed sparse rows), so that
/// forces are gathered per particle in a fixed order: no atomics, the same sums for any
/// thread count. `pp` entries index the flattened particle-pair outputs (`2 c + side`, side 0
/// for body a, 1 for body b); `pw` entries index the flattened particle-wall outputs (always
/// side 1, the particle).
#[derive(Clone, Debug, Default)]
pub struct Adjacency {
    pub pp: Csr,
    pub pw: Csr,
    /// The first [`ROW`] entries of each `pp` row, padded with [`PAD`]: the gather sums a
    /// fixed number of halves per particle, so its loop has no data-dependent exit to
    /// mispredict (callgrind's branch model put 0.9 mispredictions per particle-step there,
    /// about 60% of the step's). Longer rows go on from `pp` after these.
    pp_head: Vec<[u32; ROW]>,
}

/// Halves summed per particle without a loop exit; rows longer than this (rare outside very
/// polydisperse packings) take a second, variable loop for the rest.
pub const ROW: usize = 8;

/// Padding entry of a fixed-width row: it reads [`NEG_ZERO`], whose addition leaves every
/// sum exactly as it was (x + -0.0 == x for every x, including +0.0 and -0.0).
const PAD: u32 = u32::MAX;

const NEG_ZERO: Half = Half {
    f: [-0.0, -0.0],
    m: -0.0,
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
    pub fn build(n_particles: usize, pp: &ContactList, pw: &ContactList) -> Adjacency {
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
        let pp_head = (0..n_particles)
            .map(|i| {
                let mut row = [PAD; ROW];
                for (slot, &e) in row.iter_mut().zip(pp.of(i)) {
                    *slot = e;
                }
                row
            })
            .collect();
        Adjacency {
            pp,
            pw: Csr::build(n_particles, 2 * pw.len(), pw_items),
            pp_head,
        }
    }

    pub fn is_for(&self, n_particles: usize) -> bool {
        self.pp.start.len() == n_particles + 1 && self.pw.start.len() == n_particles + 1
    }

    /// The gather over these rows from the flattened outputs of the lists they were built from.
    /// Panics if the outputs are not those lists' (an engine bug, not an input error): that
    /// one check is what makes every read in [`Gather::sum`] safe without its own.
    pub fn gather<'a>(&'a self, pp: &'a [Half], pw: &'a [Half]) -> Gather<'a> {
        assert!(
            pp.len() == self.pp.halves && pw.len() == self.pw.halves,
            "adjacency built for other contact lists"
        );
        assert_eq!(self.pp.start.len(), self.pw.start.len());
        Gather { adj: self, pp, pw }
    }
}

/// Per-particle sums of half-contact outputs, in the fixed row order.
pub struct Gather<'a> {
    adj: &'a Adjacency,
    pp: &'a [Half],
    pw: &'a [Half],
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
        let add = |acc: &mut [f64; 3], h: &Half| {
            acc[0] += h.f[0];
            acc[1] += h.f[1];
            acc[2] += h.m;
        };
        // A select, not a branch: padding reads the neutral half.
        for &e in &self.adj.pp_head[i] {
            add(&mut acc, self.pp.get(e as usize).unwrap_or(&NEG_ZERO));
        }
        assert!(i < self.rows());
        for (csr, halves, skip) in [(&self.adj.pp, self.pp, ROW), (&self.adj.pw, self.pw, 0)] {
            // SAFETY: i < rows, so start[i] and start[i + 1] exist; rows span entries and
            // entries index below `halves`, which `gather` checked is `halves.len()` (Csr::build).
            unsafe {
                let (s, e) = (
                    *csr.start.get_unchecked(i) as usize,
                    *csr.start.get_unchecked(i + 1) as usize,
                );
                for j in s + skip.min(e - s)..e {
                    add(
                        &mut acc,
                        halves.get_unchecked(*csr.entries.get_unchecked(j) as usize),
                    );
                }
            }
        }
        acc
    }
}
