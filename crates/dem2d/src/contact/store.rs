//! Persistent contact lists. A list holds every candidate pair found by the broad phase (bodies
//! within the Verlet margin), touching or not, sorted by (a, b). Each entry carries its law and
//! state; when the list is rebuilt, the state of pairs that are still candidates is carried over
//! by a merge of the two sorted lists, and persistent (bonded) contacts are kept even when their
//! bodies have moved apart.

use std::mem::MaybeUninit;
use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::contact::law::linear::LinearState;
use crate::contact::laws::{ContactState, Law};
use crate::par::{filled, map_chunks2, map_items, split_spans};

/// What one contact does to one of its bodies this step: force (N/m) and moment (N m/m),
/// lever arm included. A view of one side of a [`ContactOut`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Half {
    pub f: [f64; 2],
    pub m: f64,
}

/// Force output of one contact for the step: the force on body b (body a gets its exact
/// opposite: every law here obeys Newton's third law, and IEEE negation is exact) and the
/// moments on a and on b. 32 bytes rather than two 24-byte halves: the force pass writes this
/// and the per-particle gather reads it every step, and at 200k particles those bytes, not the
/// arithmetic, set the pace (benchmarks/HISTORY.md, "The 32-byte contact output").
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactOut {
    /// Force on body b (on a: `-f`).
    pub f: [f64; 2],
    /// Moment on body a, on body b.
    pub m: [f64; 2],
}

impl ContactOut {
    /// Body `side`'s half (0: body a, 1: body b).
    #[inline]
    pub fn half(&self, side: usize) -> Half {
        let f = if side == 0 {
            [-self.f[0], -self.f[1]]
        } else {
            self.f
        };
        Half { f, m: self.m[side] }
    }
}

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

    /// Where the contacts of each range of bodies a sit in this list, which is sorted by
    /// (a, b): consecutive spans from the list's start, the last running to its end.
    pub fn spans(&self, ranges: &[Range<usize>]) -> Vec<Range<usize>> {
        let mut start = 0;
        let last = ranges.len().saturating_sub(1);
        let mut spans = Vec::with_capacity(ranges.len());
        for (k, r) in ranges.iter().enumerate() {
            let end = if k == last {
                self.len()
            } else {
                start + self.ids[start..].partition_point(|id| (id[0] as usize) < r.end)
            };
            spans.push(start..end);
            start = end;
        }
        spans
    }

    /// How many contacts the merge of the sorted candidate pairs `new` into the span `old` of
    /// this list keeps (see [`ContactList::merge_parts`]).
    pub fn merged_len(&self, old: Range<usize>, new: &[[u32; 2]], laws: &[Law]) -> usize {
        let (law, state) = (&self.law[old.clone()], &self.state[old.clone()]);
        let mut n = 0;
        merge_walk(&self.ids[old], new, |step| {
            n += usize::from(step.keeps(|k| persistent(laws, law[k], &state[k])));
        });
        n
    }

    /// Replace the list by the merge of each part's sorted candidate pairs with its span of the
    /// old list, carrying over the state of pairs already present and creating state for new
    /// ones with `create`; persistent contacts that are no longer candidates are kept. The
    /// parts' spans must be consecutive and cover the list ([`ContactList::spans`]).
    ///
    /// Parts split by ranges of body a give the same list, bit for bit, as one merge of all the
    /// new pairs with the whole list: both are sorted by (a, b), so that merge takes every
    /// contact of one range before any of the next. So the parts are merged independently, on
    /// threads when `parallel`, each straight into its place in the new list.
    pub fn merge_parts(
        &mut self,
        parts: Vec<MergePart>,
        laws: &[Law],
        parallel: bool,
        create: impl Fn([u32; 2]) -> (u16, ContactState) + Sync,
    ) {
        let mut old = std::mem::take(self);
        // Outputs are rewritten by the next force pass before anything reads them: the old ones
        // are freed here and the new ones made once the old list is gone, so that the merge's
        // peak holds one copy.
        drop(std::mem::take(&mut old.out));
        debug_assert_eq!(parts.last().map_or(0, |p| p.old.end), old.len());
        let lens: Vec<usize> = parts.iter().map(|p| p.len).collect();
        let (old_ids, old_law) = (&old.ids, &old.law);
        let states = split_spans(&mut old.state, parts.iter().map(|p| p.old.clone()));
        let mut next = ContactList::build_in_pieces(&lens, |pieces| {
            let work: Vec<_> = parts.into_iter().zip(states).zip(pieces).collect();
            map_items(work, parallel, |((part, state), mut piece)| {
                let (ids, law) = (&old_ids[part.old.clone()], &old_law[part.old]);
                merge_walk(ids, part.new, |step| match step {
                    Step::Old { k, .. } => {
                        // Every old state leaves its slot, kept or dropped here, so that the
                        // old list holds only placeholders afterwards.
                        let s = take_state(&mut state[k]);
                        if step.keeps(|_| persistent(laws, law[k], &s)) {
                            piece.push(ids[k], law[k], s);
                        }
                    }
                    Step::New(id) => {
                        let (l, s) = create(id);
                        piece.push(id, l, s);
                    }
                });
                piece
            })
        });
        // SAFETY: a zero length only forgets items (the worst a mistake here could do is leak).
        // The parts' merges took every state out of their spans, which cover the list, so
        // what is forgotten is placeholders that own nothing; freeing the buffer without its
        // drop pass saves a read of the whole list.
        unsafe { old.state.set_len(0) };
        next.out = filled(ContactOut::default(), next.len(), parallel);
        *self = next;
    }

    /// A list of `lens.iter().sum()` contacts (outputs left empty), whose consecutive pieces
    /// of `lens[k]` contacts `fill` writes, possibly on several threads at once, and hands back.
    /// Panics, leaking what was written, unless every piece came back full.
    fn build_in_pieces(
        lens: &[usize],
        fill: impl for<'a> FnOnce(Vec<ListPiece<'a>>) -> Vec<ListPiece<'a>>,
    ) -> ContactList {
        let total: usize = lens.iter().sum();
        let mut l = ContactList {
            ids: Vec::with_capacity(total),
            law: Vec::with_capacity(total),
            state: Vec::with_capacity(total),
            out: Vec::new(),
        };
        let full = {
            let mut ids = &mut l.ids.spare_capacity_mut()[..total];
            let mut law = &mut l.law.spare_capacity_mut()[..total];
            let mut state = &mut l.state.spare_capacity_mut()[..total];
            let mut pieces = Vec::with_capacity(lens.len());
            for &n in lens {
                let (i, rest_i) = std::mem::take(&mut ids).split_at_mut(n);
                let (a, rest_a) = std::mem::take(&mut law).split_at_mut(n);
                let (s, rest_s) = std::mem::take(&mut state).split_at_mut(n);
                (ids, law, state) = (rest_i, rest_a, rest_s);
                pieces.push(ListPiece {
                    ids: i,
                    law: a,
                    state: s,
                    len: 0,
                });
            }
            let back = fill(pieces);
            back.len() == lens.len() && back.iter().zip(lens).all(|(p, &n)| p.is_full(n))
        };
        assert!(full, "a contact list piece was not filled exactly");
        // SAFETY: the pieces are disjoint and cover the first `total` slots of each vector,
        // and every one came back full, i.e. with each of its slots written.
        unsafe {
            l.ids.set_len(total);
            l.law.set_len(total);
            l.state.set_len(total);
        }
        l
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

/// One particle range's share of a rebuild's merge ([`ContactList::merge_parts`]).
pub struct MergePart<'a> {
    /// The range's new candidate pairs, sorted.
    pub new: &'a [[u32; 2]],
    /// The old contacts whose body a lies in the range ([`ContactList::spans`]).
    pub old: Range<usize>,
    /// How many contacts the range's merge keeps ([`ContactList::merged_len`]).
    pub len: usize,
}

/// What a merge does next: take the old contact `k` of the span (`candidate`: the pair is
/// among the new candidates too), or create a contact for a new pair.
#[derive(Clone, Copy)]
enum Step {
    Old { k: usize, candidate: bool },
    New([u32; 2]),
}

impl Step {
    /// Whether the contact is in the merged list: every candidate, and an old contact that is
    /// not one any more only if it is persistent (asked of `persistent` only then).
    fn keeps(self, persistent: impl FnOnce(usize) -> bool) -> bool {
        match self {
            Step::Old { k, candidate } => candidate || persistent(k),
            Step::New(_) => true,
        }
    }
}

/// The steps of merging the sorted candidate pairs `new` into the sorted old contacts `old`,
/// in list order; a pair in both is the old contact (its state carries over).
fn merge_walk(old: &[[u32; 2]], new: &[[u32; 2]], mut step: impl FnMut(Step)) {
    let (mut i, mut j) = (0, 0);
    loop {
        let (take_old, take_new) = match (old.get(i), new.get(j)) {
            (None, None) => break,
            (Some(o), Some(n)) => (o <= n, o >= n),
            (Some(_), None) => (true, false),
            (None, Some(_)) => (false, true),
        };
        if take_old {
            step(Step::Old {
                k: i,
                candidate: take_new,
            });
            i += 1;
        } else {
            step(Step::New(new[j]));
        }
        if take_new {
            j += 1;
        }
    }
}

#[inline]
fn persistent(laws: &[Law], law: u16, state: &ContactState) -> bool {
    laws[law as usize].persistent(state)
}

/// Move a state out of the old list, leaving a placeholder that owns no heap memory.
#[inline]
fn take_state(s: &mut ContactState) -> ContactState {
    std::mem::replace(s, ContactState::Linear(LinearState::default()))
}

/// Consecutive pieces of a new list's storage ([`ContactList::build_in_pieces`]), each filled
/// by one thread.
struct ListPiece<'a> {
    ids: &'a mut [MaybeUninit<[u32; 2]>],
    law: &'a mut [MaybeUninit<u16>],
    state: &'a mut [MaybeUninit<ContactState>],
    /// Slots written so far, from the first.
    len: usize,
}

impl ListPiece<'_> {
    /// Write the next contact; panics if the piece is full already.
    #[inline]
    fn push(&mut self, id: [u32; 2], law: u16, state: ContactState) {
        let k = self.len;
        self.ids[k].write(id);
        self.law[k].write(law);
        self.state[k].write(state);
        self.len += 1;
    }

    fn is_full(&self, n: usize) -> bool {
        self.len == n && self.ids.len() == n && self.law.len() == n && self.state.len() == n
    }
}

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
    use crate::contact::LinearState;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn list(ids: Vec<[u32; 2]>, rng: &mut Pcg64) -> ContactList {
        let mut l = ContactList::default();
        let mut v = || match rng.random_range(0..8) {
            0 => 0.0,
            1 => -0.0,
            _ => rng.random_range(-1.0..1.0),
        };
        for id in ids {
            l.ids.push(id);
            l.law.push(0);
            l.state.push(ContactState::Linear(LinearState::default()));
            l.out.push(ContactOut {
                f: [v(), v()],
                m: [v(), v()],
            });
        }
        l
    }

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

    /// The merge by parts (particle ranges, on threads) must give the list one merge of the
    /// whole gives, state for state: every new pair (carrying the old state where there was
    /// one) and the old contacts that are not candidates any more only where persistent.
    #[test]
    fn merge_by_parts_is_one_merge() {
        let n = 300usize;
        let mut rng = Pcg64::seed_from_u64(11);
        let pairs = |k: usize, rng: &mut Pcg64| {
            let mut v: Vec<[u32; 2]> = (0..k)
                .map(|_| {
                    let a = rng.random_range(0..n as u32 - 8);
                    [a, a + rng.random_range(1..8)]
                })
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let laws = [
            Law::from_params("linear", &[("kn".into(), 1e6)]).unwrap(),
            Law::from_params(
                "linear_pbond",
                &[
                    ("kn".into(), 1e6),
                    ("pb_kn".into(), 1e9),
                    ("pb_ten".into(), 1e6),
                    ("pb_coh".into(), 1e6),
                ],
            )
            .unwrap(),
        ];
        // Old contacts: linear ones, bonded ones (persistent) and unbonded ones, each state
        // marked by its contact's number.
        let mut old = ContactList::default();
        for (c, id) in pairs(600, &mut rng).into_iter().enumerate() {
            let lin = LinearState {
                kn: c as f64,
                ..LinearState::default()
            };
            let (law, state) = match rng.random_range(0..3) {
                0 => (0, ContactState::Linear(lin)),
                k => (
                    1,
                    ContactState::ParallelBond(crate::contact::ParallelBondState {
                        lin,
                        bond: (k == 1).then(Box::default),
                    }),
                ),
            };
            old.push(id, law, state);
            old.out.push(ContactOut::default());
        }
        let new = pairs(600, &mut rng);
        let create = |[a, b]: [u32; 2]| {
            let kn = -f64::from(a * 1000 + b);
            let lin = LinearState {
                kn,
                ..LinearState::default()
            };
            (0, ContactState::Linear(lin))
        };
        let merge = |chunk: usize, parallel: bool| {
            let mut list = old.clone();
            let ranges: Vec<_> = (0..n)
                .step_by(chunk)
                .map(|s| s..(s + chunk).min(n))
                .collect();
            let spans = list.spans(&ranges);
            let news: Vec<&[[u32; 2]]> = ranges
                .iter()
                .map(|r| {
                    let lo = new.partition_point(|id| (id[0] as usize) < r.start);
                    let hi = new.partition_point(|id| (id[0] as usize) < r.end);
                    &new[lo..hi]
                })
                .collect();
            let parts = news
                .into_iter()
                .zip(spans)
                .map(|(new, old)| MergePart {
                    new,
                    len: list.merged_len(old.clone(), new, &laws),
                    old,
                })
                .collect();
            list.merge_parts(parts, &laws, parallel, create);
            list
        };
        let whole = merge(n, false);
        let show = |l: &ContactList| format!("{:?} {:?} {:?} {:?}", l.ids, l.law, l.state, l.out);
        for (chunk, parallel) in [(37, false), (37, true), (1, true), (64, true)] {
            assert_eq!(
                show(&merge(chunk, parallel)),
                show(&whole),
                "chunks of {chunk}"
            );
        }
        // And the whole merge is the one described above.
        let mut want: Vec<[u32; 2]> = new.clone();
        for (c, id) in old.ids.iter().enumerate() {
            if laws[old.law[c] as usize].persistent(&old.state[c]) {
                want.push(*id);
            }
        }
        want.sort_unstable();
        want.dedup();
        assert_eq!(whole.ids, want);
        for (c, id) in whole.ids.iter().enumerate() {
            let kn = match &whole.state[c] {
                ContactState::Linear(s) => s.kn,
                ContactState::ParallelBond(s) => s.lin.kn,
                ContactState::SmoothJoint(_) => unreachable!(),
            };
            match old.ids.binary_search(id) {
                Ok(o) => assert_eq!((kn, whole.law[c]), (o as f64, old.law[o])),
                Err(_) => assert_eq!((kn, whole.law[c]), (-f64::from(id[0] * 1000 + id[1]), 0)),
            }
        }
        assert_eq!(whole.out.len(), whole.len());
    }
}
