//! Stress servo on a set of walls (PFC's servo mechanism; docs/engine.md, "Walls and servos").
//!
//! v = G (sigma_target - sigma_measured), clipped to +-v_max, applied along the servo direction
//! (the direction that compresses the specimen). G = alpha A / (k_sum dt) with A the loaded area
//! (length times t = 1 m), k_sum the sum of the normal stiffness of the walls' active contacts,
//! and alpha ~ 0.5 for stability. With this gain the stress error shrinks by the factor
//! (1 - alpha) per step when the specimen responds like its contact springs.
//!
//! Normal boundary conditions: CNL keeps sigma_target = sigma_n0; CNS (the CNS roughness study's
//! eq. 16, after Indraratna et al. 2015) sets sigma_target = sigma_n0 + k_cns delta_n with delta_n
//! the dilation-positive displacement of the walls (against the servo direction) since the
//! reference was set.

use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive, Error, Result};
use crate::walls::Wall;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum NormalMode {
    /// Constant normal load.
    Cnl,
    /// Constant normal stiffness k_cns (Pa/m).
    Cns { k_cns: f64 },
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Servo {
    pub walls: Vec<usize>,
    /// Unit vector along which the walls move to compress the specimen.
    pub direction: [f64; 2],
    /// Loaded area per unit thickness (m): the length over which the stress is measured.
    pub area: f64,
    /// sigma_n0 (Pa, compression positive).
    pub target0: f64,
    pub mode: NormalMode,
    pub gain: f64,
    pub vmax: f64,
    pub enabled: bool,
    /// Wall displacement along `direction` accumulated since the reference was set (m).
    pub displacement: f64,
    /// At the last update: the dilation-positive displacement delta_n (m), the measured and
    /// target stresses (Pa) and the servo velocity (m/s).
    pub delta_n: f64,
    pub measured: f64,
    pub target: f64,
    pub velocity: f64,
}

impl Servo {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        walls: Vec<usize>,
        n_walls: usize,
        direction: [f64; 2],
        area: f64,
        target: f64,
        mode: NormalMode,
        gain: f64,
        vmax: f64,
    ) -> Result<Servo> {
        if walls.is_empty() {
            return Err(Error::invalid(
                "servo.walls",
                "a servo needs at least one wall",
            ));
        }
        for &w in &walls {
            if w >= n_walls {
                return Err(Error::Index {
                    what: "wall",
                    index: w,
                    count: n_walls,
                });
            }
        }
        let len = (direction[0] * direction[0] + direction[1] * direction[1]).sqrt();
        if !len.is_finite() || len == 0.0 {
            return Err(Error::invalid(
                "servo.direction",
                "must be a non-zero finite vector",
            ));
        }
        positive("servo.area", area)?;
        non_negative("servo.target_stress", target)?;
        positive("servo.gain", gain)?;
        if gain >= 1.0 {
            return Err(Error::invalid(
                "servo.gain",
                format!("{gain} must be < 1 for stability"),
            ));
        }
        positive("servo.vmax", vmax)?;
        if let NormalMode::Cns { k_cns } = mode {
            non_negative("servo.k_cns", k_cns)?;
        }
        Ok(Servo {
            walls,
            direction: [direction[0] / len, direction[1] / len],
            area,
            target0: target,
            mode,
            gain,
            vmax,
            enabled: true,
            displacement: 0.0,
            delta_n: 0.0,
            measured: 0.0,
            target,
            velocity: 0.0,
        })
    }

    /// Dilation-positive normal displacement since the reference (m), now.
    pub fn normal_displacement(&self) -> f64 {
        -self.displacement
    }

    /// Make the current wall position the reference for delta_n (e.g. when shearing starts).
    pub fn reset_reference(&mut self) {
        self.displacement = 0.0;
    }

    /// Measure the stress on the walls and set their velocity along the servo direction.
    pub fn update(&mut self, walls: &mut [Wall], dt: f64) {
        let d = self.direction;
        let (mut force, mut ksum) = (0.0, 0.0);
        for &w in &self.walls {
            // The particles push the walls against the compression direction.
            force -= walls[w].force[0] * d[0] + walls[w].force[1] * d[1];
            ksum += walls[w].stiffness_sum;
        }
        self.measured = force / self.area;
        self.delta_n = self.normal_displacement();
        self.target = match self.mode {
            NormalMode::Cnl => self.target0,
            NormalMode::Cns { k_cns } => self.target0 + k_cns * self.delta_n,
        };
        if !self.enabled {
            return;
        }
        let err = self.target - self.measured;
        let v = if ksum > 0.0 {
            self.gain * self.area / (ksum * dt) * err
        } else if err > 0.0 {
            self.vmax // nothing touches yet: approach at full speed
        } else {
            0.0
        };
        let v = v.clamp(-self.vmax, self.vmax);
        self.velocity = v;
        for &w in &self.walls {
            let vel = &mut walls[w].velocity;
            let along = vel[0] * d[0] + vel[1] * d[1];
            vel[0] += (v - along) * d[0];
            vel[1] += (v - along) * d[1];
        }
    }

    /// Called after the walls moved by their velocity for one step.
    pub fn advance(&mut self, dt: f64) {
        if self.enabled {
            self.displacement += self.velocity * dt;
        }
    }
}
