//! One contact law per file (and the linear law's batch form for the force pass, which gives
//! its results bit for bit).

pub mod linear;
pub mod linear_lanes;
pub mod parallel_bond;
pub mod smooth_joint;
