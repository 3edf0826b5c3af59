//! Contact laws in the world: defining them by name and kind, and which contacts get which.

use super::World;
use crate::contact::params::{to_params, Param};
use crate::contact::Law;
use crate::error::{Error, Result};

impl World {
    /// Define (or redefine with new parameters) a named contact law; returns its index.
    /// `params` are (name, value) pairs: plain numbers (SI units, angles in radians), or
    /// [`Param`]s where flags are among them.
    pub fn define_law<S: AsRef<str>, P: Copy + Into<Param>>(
        &mut self,
        name: &str,
        kind: &str,
        params: &[(S, P)],
    ) -> Result<u16> {
        let law = Law::from_params(kind, &to_params(params))?;
        if let Some(i) = self.law_names.iter().position(|n| n == name) {
            if self.laws[i].kind() != law.kind() {
                return Err(Error::invalid(
                    format!("law {name:?}"),
                    format!(
                        "already defined as a {} law; choose another name",
                        self.laws[i].kind()
                    ),
                ));
            }
            // A wall's law redefined must still be one a wall can use (as `add_wall` checks).
            if self.walls.iter().any(|w| w.law as usize == i) {
                check_wall_law(name, &law)?;
            }
            self.laws[i] = law;
            return Ok(i as u16);
        }
        if self.laws.len() >= u16::MAX as usize {
            return Err(Error::invalid("laws", "too many laws"));
        }
        self.laws.push(law);
        self.law_names.push(name.to_string());
        Ok((self.laws.len() - 1) as u16)
    }

    pub fn law_index(&self, name: &str) -> Result<u16> {
        self.law_names
            .iter()
            .position(|n| n == name)
            .map(|i| i as u16)
            .ok_or_else(|| Error::UndefinedLaw(name.to_string()))
    }

    /// The law of particle-particle contacts that no group-pair entry matches. Applies to
    /// contacts created from now on.
    pub fn set_default_law(&mut self, name: &str) -> Result<()> {
        self.assign.default_law = Some(self.law_index(name)?);
        self.dirty = true;
        Ok(())
    }

    /// Contacts created from now on between groups `ga` and `gb` get law `name`.
    pub fn assign_law(&mut self, ga: u32, gb: u32, name: &str) -> Result<()> {
        let l = self.law_index(name)?;
        self.assign.set(ga, gb, l);
        self.dirty = true;
        Ok(())
    }
}

/// Refuse a law that a wall contact cannot use (the law says which, and why).
pub(super) fn check_wall_law(name: &str, law: &Law) -> Result<()> {
    law.check_wall_use(name)
}
