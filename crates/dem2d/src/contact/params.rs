//! A law's named parameters as they cross into the engine: numbers in SI units (angles in
//! radians, like every other angle in the engine) and on / off flags as booleans. [`LawParams`]
//! checks a law's given parameters against the names it knows and hands them out by kind, so a
//! flag given as a number (or a number as a flag) is an error naming the parameter rather than a
//! silent 0 / 1 convention.

use crate::error::{Error, Result};

/// One parameter's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Param {
    /// A quantity in SI units; angles in radians.
    Number(f64),
    /// An on / off switch.
    Flag(bool),
}

impl From<f64> for Param {
    fn from(v: f64) -> Self {
        Param::Number(v)
    }
}

impl From<bool> for Param {
    fn from(v: bool) -> Self {
        Param::Flag(v)
    }
}

impl std::fmt::Display for Param {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Param::Number(v) => write!(f, "{v}"),
            Param::Flag(v) => write!(f, "{v}"),
        }
    }
}

/// `(name, value)` pairs with any value type that converts into a [`Param`] (plain `f64` lists
/// included), as owned pairs.
pub fn to_params<S: AsRef<str>, P: Copy + Into<Param>>(list: &[(S, P)]) -> Vec<(String, Param)> {
    list.iter()
        .map(|(k, v)| (k.as_ref().to_string(), (*v).into()))
        .collect()
}

/// A law's given parameters, checked against the names the law knows.
pub struct LawParams<'a> {
    law: &'a str,
    given: &'a [(String, Param)],
}

impl<'a> LawParams<'a> {
    /// Check `given` against `known`: an unknown name is an error naming the law and every known
    /// name; a number must be finite.
    pub fn new(law: &'a str, given: &'a [(String, Param)], known: &[&str]) -> Result<Self> {
        for (name, value) in given {
            if !known.contains(&name.as_str()) {
                return Err(Error::UnknownParam {
                    law: law.to_string(),
                    param: name.clone(),
                    known: known.join(", "),
                });
            }
            if let Param::Number(v) = value {
                if !v.is_finite() {
                    return Err(Error::invalid(
                        format!("{law}.{name}"),
                        format!("{v} is not finite"),
                    ));
                }
            }
        }
        Ok(LawParams { law, given })
    }

    fn get(&self, name: &str) -> Option<Param> {
        // The last value given wins, as keyword arguments and dict updates behave.
        self.given
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }

    /// A number parameter; None when not given.
    pub fn number(&self, name: &str) -> Result<Option<f64>> {
        match self.get(name) {
            None => Ok(None),
            Some(Param::Number(v)) => Ok(Some(v)),
            Some(Param::Flag(v)) => Err(Error::invalid(
                format!("{}.{name}", self.law),
                format!("{v} must be a number (SI units, angles in radians), not a flag"),
            )),
        }
    }

    /// A flag parameter; false when not given.
    pub fn flag(&self, name: &str) -> Result<bool> {
        match self.get(name) {
            None => Ok(false),
            Some(Param::Flag(v)) => Ok(v),
            Some(Param::Number(v)) => Err(Error::invalid(
                format!("{}.{name}", self.law),
                format!("{v} must be true or false (a flag)"),
            )),
        }
    }

    /// The given pairs whose names are in `names`, for a law built on another's parameters.
    pub fn subset(&self, names: &[&str]) -> Vec<(String, Param)> {
        self.given
            .iter()
            .filter(|(n, _)| names.contains(&n.as_str()))
            .cloned()
            .collect()
    }
}

/// An angle in radians checked to lie in [0, pi/2): the friction and dilation angles the laws
/// take the tangent of. The error gives the value in degrees too, as users think of it.
pub fn check_angle(law: &str, name: &str, rad: f64) -> Result<()> {
    if rad.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&rad) {
        Ok(())
    } else {
        Err(Error::invalid(
            format!("{law}.{name}"),
            format!(
                "{rad} rad ({} deg) must be in [0, pi/2) rad, i.e. [0, 90) deg",
                rad.to_degrees()
            ),
        ))
    }
}
