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
use crate::par::{filled, map_items, split_spans};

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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::contact::LinearState;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// A list of contacts `ids` with random outputs (zeros of both signs among them).
    pub(crate) fn list(ids: Vec<[u32; 2]>, rng: &mut Pcg64) -> ContactList {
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
            Law::from_params("linear", &[("kn".into(), 1e6.into())]).unwrap(),
            Law::from_params(
                "linear_pbond",
                &[
                    ("kn".into(), 1e6.into()),
                    ("pb_kn".into(), 1e9.into()),
                    ("pb_ten".into(), 1e6.into()),
                    ("pb_coh".into(), 1e6.into()),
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
