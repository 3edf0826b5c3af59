//! The engine's error type. Every user input is checked and reported through [`Error`]; the
//! engine never panics on bad input. Messages name the offending field and value.

use thiserror::Error;

/// Errors the engine returns across its public API.
#[derive(Debug, Error)]
pub enum Error {
    /// A value that is out of range, non-finite or inconsistent. `field` names it as the user
    /// wrote it (e.g. `radii[12]`, `linear.kn`).
    #[error("invalid {field}: {reason}")]
    Invalid { field: String, reason: String },
    /// Arrays that must have one entry per particle (or wall) have different lengths.
    #[error("length mismatch: {field} has {got} entries, expected {expected}")]
    Length {
        field: String,
        got: usize,
        expected: usize,
    },
    /// A contact law name that no law answers to.
    #[error("unknown contact law kind {0:?}; known kinds: {1}")]
    UnknownLaw(String, String),
    /// A law instance name that was never defined with `define_law`.
    #[error("no contact law named {0:?} has been defined")]
    UndefinedLaw(String),
    /// A parameter name that the chosen law does not have.
    #[error("unknown parameter {param:?} for the {law} law; known: {known}")]
    UnknownParam {
        law: String,
        param: String,
        known: String,
    },
    /// An index (particle, wall, servo) that does not exist.
    #[error("{what} index {index} out of range (there are {count})")]
    Index {
        what: &'static str,
        index: usize,
        count: usize,
    },
    /// The blow-up guard stopped the run. `cause` says what probably went wrong.
    #[error("simulation unstable at step {step}: {detail}. Likely cause: {cause}")]
    Unstable {
        step: u64,
        detail: String,
        cause: String,
    },
    /// An input refused with a message of its own: the wording these checks had when the
    /// bindings made them, which callers match on.
    #[error("{0}")]
    Input(String),
    /// Checkpoint reading or writing failed.
    #[error("checkpoint {path}: {reason}")]
    Checkpoint { path: String, reason: String },
}

impl Error {
    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;

/// Check that a value is finite; `field` names it in the error.
pub(crate) fn finite(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(field, format!("{v} is not a finite number")))
    }
}

/// Check that a value is finite and strictly positive.
pub(crate) fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(
            field,
            format!("{v} must be a finite number > 0"),
        ))
    }
}

/// Check that a value is finite and not negative.
pub(crate) fn non_negative(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(
            field,
            format!("{v} must be a finite number >= 0"),
        ))
    }
}
