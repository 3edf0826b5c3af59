//! One contact law per folder: its scalar form in `mod.rs` and, where the force pass has one, its
//! batch form in `lanes.rs`, which gives the scalar form's results bit for bit.

pub mod linear;
pub mod parallel_bond;
pub mod smooth_joint;
