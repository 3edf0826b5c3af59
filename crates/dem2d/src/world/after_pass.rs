//! What the laws do after each force pass (`LawHooks::after_force_pass`): each law that asks
//! for it reads the states of its particle-particle contacts, and may set its own parameters for
//! the next pass (the smooth joint's mobilised start takes its mean mobilisation from them).
//!
//! One serial pass per such law over the particle-particle contacts in list order, so whatever
//! a law sums does not depend on the thread count, and from the contacts' states only, so a
//! restored checkpoint (which carries the law's parameters) goes on as the original.

use super::World;
use crate::contact::{with_each_law, ContactLaw, LawHooks, LawState};

impl World {
    /// Give each law that wants it the states of its contacts from the last force pass; one
    /// look at each law when none does.
    pub(crate) fn after_force_pass(&mut self) {
        let list = &self.pp;
        for (l, law) in self.laws.iter_mut().enumerate() {
            with_each_law!(law, |law| {
                if law.after_force_pass_wanted() {
                    law.after_force_pass(states_of(law, list, l));
                }
            })
        }
    }
}

/// The states of law `l`'s contacts in `list`, in list order (a state of another kind, only in a
/// corrupt checkpoint, is skipped).
fn states_of<'a, L: LawState>(
    _law: &L,
    list: &'a crate::contact::store::ContactList,
    l: usize,
) -> impl Iterator<Item = &'a <L as ContactLaw>::State>
where
    <L as ContactLaw>::State: 'a,
{
    list.law
        .iter()
        .zip(&list.state)
        .filter(move |(k, _)| **k as usize == l)
        .filter_map(|(_, s)| L::state(s))
}
