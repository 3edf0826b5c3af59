//! One contact law per file, and the batch forms of the linear law and the parallel bond for the
//! force pass (`*_lanes.rs`), which give their results bit for bit.

pub mod linear;
pub mod linear_lanes;
pub mod parallel_bond;
pub mod parallel_bond_lanes;
pub mod smooth_joint;
