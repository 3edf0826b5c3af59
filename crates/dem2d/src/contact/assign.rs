//! The contact-law assignment rule (like PFC's contact model assignment table): a new contact
//! gets its law from the two bodies' groups. Joint sides take precedence over this table (the
//! rebuild in world/rebuild.rs, joints.rs; docs/engine.md), and bonds are installed apart from it
//! (world/bonds.rs).

use serde::{Deserialize, Serialize};

/// Group-pair table. Entries are unordered pairs: (a, b) also matches (b, a).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct AssignRule {
    /// Law for particle-particle contacts that no entry matches.
    pub default_law: Option<u16>,
    pub pairs: Vec<(u32, u32, u16)>,
}

impl AssignRule {
    /// The law of a new contact between particles of groups `ga` and `gb`.
    #[inline]
    pub fn law_for(&self, ga: u32, gb: u32) -> Option<u16> {
        self.pairs
            .iter()
            .rev() // the latest entry wins, so users can override an earlier assignment
            .find(|(a, b, _)| (*a == ga && *b == gb) || (*a == gb && *b == ga))
            .map(|e| e.2)
            .or(self.default_law)
    }

    pub fn set(&mut self, ga: u32, gb: u32, law: u16) {
        self.pairs.push((ga, gb, law));
    }
}
