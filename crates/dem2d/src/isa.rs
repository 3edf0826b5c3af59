//! Which vector instructions the batch forms (forces/batch.rs, integrate/batch.rs) run with.
//! Each batch form is compiled three times, for AVX-512, for AVX2 and for the x86-64 baseline
//! (any other architecture has only the last); every build gives the same bits, so the choice
//! is only about speed, and this is the one place that makes it.

/// An instruction set a batch form is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    Avx512,
    Avx2,
    Baseline,
}

/// The best instruction set this CPU supports (the detection is cached by the standard
/// library: one atomic load per call).
#[inline]
pub fn best() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return Isa::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return Isa::Avx2;
        }
    }
    Isa::Baseline
}
