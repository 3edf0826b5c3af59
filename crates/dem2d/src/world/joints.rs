//! Joints in the world: adding one (every particle records its side; contacts already across
//! it are cut), normalising its sections, and joint-side checking (the rules are in `crate::joints`).

use super::World;
use crate::contact::{Law, Pair};
use crate::error::{Error, Result};
use crate::geometry::{arc_length, side_of, validate_polyline};
use crate::joints::{Joint, MAX_JOINTS};

impl World {
    /// Add a joint along `polyline` whose contacts use the smooth-joint law `law_name`; returns
    /// its index. Every particle records its side of it now (see the module header).
    pub fn add_joint(&mut self, polyline: &[[f64; 2]], law_name: &str) -> Result<usize> {
        validate_polyline(polyline)?;
        let l = self.law_index(law_name)?;
        if !self.laws[l as usize].joins() {
            return Err(Error::invalid(
                format!("law {law_name:?}"),
                format!(
                    "is a {} law; a joint needs a {} law",
                    self.laws[l as usize].kind(),
                    Law::joint_kinds().join(" or ")
                ),
            ));
        }
        let j = self.joints.list.len();
        if j >= MAX_JOINTS {
            return Err(Error::invalid(
                "joints",
                format!("at most {MAX_JOINTS} joints (one bit each per particle)"),
            ));
        }
        let p = &self.particles;
        for i in 0..p.len() {
            self.joints.sides[i] |= (side_of(polyline, [p.x[i], p.y[i]]) as u32) << j;
        }
        self.joints.list.push(Joint {
            points: polyline.to_vec(),
            law: l,
            section_scale: 1.0,
            reference: Vec::new(),
        });
        if self.joints.checking {
            // Contacts that already cross the new joint become smooth joints now.
            for c in 0..self.pp.len() {
                let [a, b] = self.pp.ids[c];
                let (a, b) = (a as usize, b as usize);
                let lowest = (self.joints.sides[a] ^ self.joints.sides[b]).trailing_zeros();
                if let Some(x) = self.joints.across(p, a, b) {
                    if lowest as usize == j {
                        let pair = Pair::Particles {
                            ra: p.r[a],
                            rb: p.r[b],
                        };
                        self.pp.law[c] = l;
                        self.pp.state[c] =
                            self.laws[l as usize].new_joint_state(pair, x.nj, x.scale, x.reference);
                    }
                }
            }
        }
        // The time step must see the new stiffnesses.
        self.dirty = true;
        Ok(j)
    }

    /// Scale the sections of joint `joint`'s contacts so that those carrying load now (bonded,
    /// or closed) add up to the joint's length, the polyline's arc length (t = 1 m); contacts
    /// that form across it later get the same factor (module header, "Sections"). Each
    /// contact keeps its closure and its shear stress, so its forces change by the factor's
    /// ratio: call it at a reference state (a seated or consolidated joint), before the
    /// loading the joint is measured in. Calling it again re-scales from the law's own
    /// sections. Returns the factor; an error if the joint does not exist or no contact
    /// across it carries load.
    pub fn normalize_joint_sections(&mut self, joint: usize) -> Result<f64> {
        let Some(jt) = self.joints.list.get(joint) else {
            return Err(Error::invalid(
                "joint",
                format!("{joint} does not exist ({} joints)", self.joints.list.len()),
            ));
        };
        let l = jt.law;
        let law = &self.laws[l as usize];
        if law.natural_section(1.0, 1.0).is_none() {
            return Err(Error::invalid("joints", "a joint refers to a missing law"));
        }
        let length = arc_length(&jt.points);
        let p = &self.particles;
        // Summed in contact order: deterministic.
        let mine = self.contacts_of_joint(joint, l);
        let natural = |c: usize| {
            let [a, b] = self.pp.ids[c];
            let section = law.natural_section(p.r[a as usize], p.r[b as usize]);
            section.unwrap_or(0.0) // Some for this law: checked above
        };
        let loaded: f64 = mine
            .iter()
            .filter(|&&c| law.active(&self.pp.state[c]))
            .map(|&c| natural(c))
            .sum();
        if loaded <= 0.0 {
            return Err(Error::invalid(
                format!("joint {joint}"),
                "no contact across it carries load: seat the joint before normalising its \
                 sections",
            ));
        }
        let scale = length / loaded;
        for &c in &mine {
            let area = scale * natural(c);
            law.set_section(&mut self.pp.state[c], area);
        }
        self.joints.list[joint].section_scale = scale;
        // The time step must see the new stiffnesses.
        self.dirty = true;
        Ok(scale)
    }

    /// Take the particles' present positions as joint `joint`'s unloaded surfaces (the module
    /// header of `crate::joints`, "Reference"): every contact across it starts again from them,
    /// unloaded (keeping the joint's section factor), and contacts that form across it later
    /// start with their offset from them. For a cut joint, right after the cut. Errors if the
    /// joint does not exist.
    pub fn set_joint_reference(&mut self, joint: usize) -> Result<()> {
        let Some(jt) = self.joints.list.get_mut(joint) else {
            return Err(Error::invalid(
                "joint",
                format!("{joint} does not exist ({} joints)", self.joints.list.len()),
            ));
        };
        let p = &self.particles;
        jt.reference = p.x.iter().zip(&p.y).map(|(&x, &y)| [x, y]).collect();
        let l = jt.law;
        for c in self.contacts_of_joint(joint, l) {
            let [a, b] = self.pp.ids[c];
            let (a, b) = (a as usize, b as usize);
            if let Some(x) = self.joints.across(p, a, b) {
                let pair = Pair::Particles {
                    ra: p.r[a],
                    rb: p.r[b],
                };
                self.pp.state[c] =
                    self.laws[l as usize].new_joint_state(pair, x.nj, x.scale, x.reference);
            }
        }
        self.dirty = true;
        Ok(())
    }

    /// The contacts of joint `joint`, whose law is `law`: of that law, across the joint, and it
    /// the lowest joint between their discs (the rule `Joints::across` assigns by), in contact
    /// order.
    fn contacts_of_joint(&self, joint: usize, law: u16) -> Vec<usize> {
        let sides = &self.joints.sides;
        (0..self.pp.len())
            .filter(|&c| {
                let [a, b] = self.pp.ids[c];
                let diff = sides[a as usize] ^ sides[b as usize];
                self.pp.law[c] == law && diff != 0 && diff.trailing_zeros() as usize == joint
            })
            .collect()
    }

    /// The section factor of joint `joint` (1 until normalised).
    pub fn joint_section_scale(&self, joint: usize) -> Result<f64> {
        self.joints
            .list
            .get(joint)
            .map(|j| j.section_scale)
            .ok_or_else(|| Error::invalid("joint", format!("{joint} does not exist")))
    }

    /// The reference positions of joint `joint` (one per particle; empty when it has none:
    /// `set_joint_reference`).
    pub fn joint_reference(&self, joint: usize) -> Result<&[[f64; 2]]> {
        self.joints
            .list
            .get(joint)
            .map(|j| j.reference.as_slice())
            .ok_or_else(|| Error::invalid("joint", format!("{joint} does not exist")))
    }

    /// Switch joint-side checking on or off for contacts formed from now on.
    pub fn set_joint_side_checking(&mut self, on: bool) {
        self.joints.checking = on;
    }

    pub fn joint_side_checking(&self) -> bool {
        self.joints.checking
    }

    /// Per particle, bit j set when the particle is recorded on side 2 of joint j.
    pub fn joint_sides(&self) -> &[u32] {
        &self.joints.sides
    }
}
