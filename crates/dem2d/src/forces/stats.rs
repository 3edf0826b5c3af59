//! What one force pass reports besides the forces: overlaps for the blow-up guard, energy
//! terms, active contacts and bond failures, summed in chunk order.

use crate::contact::FailureInfo;

/// Reductions of one force pass, summed in chunk order.
#[derive(Clone, Debug, Default)]
pub struct ForceStats {
    /// Largest overlap divided by the smaller radius of its pair, among the contacts beyond
    /// the blow-up guard's limit (0 when none is).
    pub max_overlap_ratio: f64,
    /// Index of the contact with that overlap.
    pub worst_contact: usize,
    pub friction: f64,
    pub dashpot: f64,
    /// Energy the laws put into contacts with no force's work (`LawOutput::supplied`).
    pub supplied: f64,
    pub active: usize,
    /// Bonds that broke this pass: (contact index, how), in contact order.
    pub failures: Vec<(usize, FailureInfo)>,
}

impl ForceStats {
    pub(super) fn combine(parts: Vec<ForceStats>) -> ForceStats {
        let mut s = ForceStats::default();
        for p in parts {
            if p.max_overlap_ratio > s.max_overlap_ratio {
                s.max_overlap_ratio = p.max_overlap_ratio;
                s.worst_contact = p.worst_contact;
            }
            s.friction += p.friction;
            s.dashpot += p.dashpot;
            s.supplied += p.supplied;
            s.active += p.active;
            s.failures.extend(p.failures);
        }
        s
    }
}
