//! Walls and the servos that drive them: adding, removing, moving.

use super::laws::check_wall_law;
use super::World;
use crate::contact::adjacency::Adjacency;
use crate::error::{finite, Error, Result};
use crate::servo::{NormalMode, Servo};
use crate::walls::Wall;

impl World {
    /// Add a wall segment using law `law` for its contacts; returns its index.
    pub fn add_wall(
        &mut self,
        p0: [f64; 2],
        p1: [f64; 2],
        velocity: [f64; 2],
        law: &str,
        group: u32,
    ) -> Result<usize> {
        let l = self.law_index(law)?;
        check_wall_law(law, &self.laws[l as usize])?;
        self.walls.push(Wall::new(p0, p1, velocity, l, group)?);
        self.wall_ref.push([0.0, 0.0]);
        self.dirty = true;
        Ok(self.walls.len() - 1)
    }

    /// Remove walls (e.g. the side walls of a specimen once it is generated). Their contacts go
    /// with them; the remaining walls are renumbered in order. A wall driven by a servo cannot
    /// be removed.
    pub fn remove_walls(&mut self, walls: &[usize]) -> Result<()> {
        let n = self.walls.len();
        let mut gone = vec![false; n];
        for &w in walls {
            if w >= n {
                return Err(Error::Index {
                    what: "wall",
                    index: w,
                    count: n,
                });
            }
            if self.servos.iter().any(|s| s.walls.contains(&w)) {
                return Err(Error::invalid(
                    format!("wall {w}"),
                    "is driven by a servo and cannot be removed",
                ));
            }
            gone[w] = true;
        }
        let mut new_index = vec![u32::MAX; n];
        let mut next = 0u32;
        for w in 0..n {
            if !gone[w] {
                new_index[w] = next;
                next += 1;
            }
        }
        let mut k = 0;
        self.walls.retain(|_| {
            k += 1;
            !gone[k - 1]
        });
        let mut k = 0;
        self.wall_ref.retain(|_| {
            k += 1;
            !gone[k - 1]
        });
        for s in &mut self.servos {
            for w in &mut s.walls {
                *w = new_index[*w] as usize;
            }
        }
        self.pw
            .retain_remap_a(|a| (new_index[a as usize] != u32::MAX).then(|| new_index[a as usize]));
        self.adj = Adjacency::default(); // rebuilt from the lists before the next step
        Ok(())
    }

    pub fn wall_mut(&mut self, i: usize) -> Result<&mut Wall> {
        let count = self.walls.len();
        self.walls.get_mut(i).ok_or(Error::Index {
            what: "wall",
            index: i,
            count,
        })
    }

    /// Set a wall's velocity (m/s).
    pub fn set_wall_velocity(&mut self, i: usize, v: [f64; 2]) -> Result<()> {
        finite("wall velocity.x", v[0])?;
        finite("wall velocity.y", v[1])?;
        self.wall_mut(i)?.velocity = v;
        Ok(())
    }

    /// Add a stress servo on `walls`; see [`Servo`]. `area` defaults to the walls' total length.
    #[allow(clippy::too_many_arguments)]
    pub fn add_servo(
        &mut self,
        walls: Vec<usize>,
        direction: [f64; 2],
        target: f64,
        area: Option<f64>,
        mode: NormalMode,
        gain: f64,
        vmax: f64,
    ) -> Result<usize> {
        let n = self.walls.len();
        let area = match area {
            Some(a) => a,
            None => walls
                .iter()
                .filter(|&&w| w < n)
                .map(|&w| self.walls[w].length())
                .sum(),
        };
        self.servos.push(Servo::new(
            walls, n, direction, area, target, mode, gain, vmax,
        )?);
        Ok(self.servos.len() - 1)
    }

    /// Remove servo `i` (the servos after it move down by one); its walls keep the velocity
    /// it last gave them. A servo that only prepared the specimen (shear box genesis seats
    /// its blocks by one) so leaves its walls free to be removed later.
    pub fn remove_servo(&mut self, i: usize) -> Result<Servo> {
        let count = self.servos.len();
        if i >= count {
            return Err(Error::Index {
                what: "servo",
                index: i,
                count,
            });
        }
        Ok(self.servos.remove(i))
    }

    pub fn servo_mut(&mut self, i: usize) -> Result<&mut Servo> {
        let count = self.servos.len();
        self.servos.get_mut(i).ok_or(Error::Index {
            what: "servo",
            index: i,
            count,
        })
    }

    /// Servo `i`, for reading its state.
    pub fn servo(&self, i: usize) -> Result<&Servo> {
        self.servos
            .get(i)
            .ok_or_else(|| Error::Input(format!("servo index {i} out of range")))
    }

    /// Set servo `i`'s target stress (Pa, compression positive, finite and >= 0).
    pub fn set_servo_target(&mut self, i: usize, target_stress: f64) -> Result<()> {
        if !(target_stress.is_finite() && target_stress >= 0.0) {
            return Err(Error::Input(format!(
                "target_stress = {target_stress} must be a finite number >= 0"
            )));
        }
        self.servo_mut(i)?.target0 = target_stress;
        Ok(())
    }

    /// Switch servo `i` on or off; off, it leaves its walls' velocity as it is.
    pub fn set_servo_enabled(&mut self, i: usize, enabled: bool) -> Result<()> {
        self.servo_mut(i)?.enabled = enabled;
        Ok(())
    }

    /// Set servo `i`'s integral gain (`Servo::set_integral_gain`; 0, the default, is PFC's
    /// proportional servo).
    pub fn set_servo_integral_gain(&mut self, i: usize, beta: f64) -> Result<()> {
        self.servo_mut(i)?.set_integral_gain(beta)
    }

    /// Make servo `i`'s walls' current position the reference of its delta_n.
    pub fn reset_servo_reference(&mut self, i: usize) -> Result<()> {
        self.servo_mut(i)?.reset_reference();
        Ok(())
    }
}
