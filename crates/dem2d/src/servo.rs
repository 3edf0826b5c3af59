//! Stress servo on a set of walls (PFC's servo mechanism; docs/engine.md, "Walls and servos").
//!
//! v = G (sigma_target - sigma_measured), clipped to +-v_max, applied along the servo direction
//! (the direction that compresses the specimen). G = alpha A / (k_sum dt) with A the loaded area
//! (length times t = 1 m), k_sum the sum of the normal stiffness of the walls' active contacts,
//! and alpha ~ 0.5 for stability. With this gain the stress error shrinks by the factor
//! (1 - alpha) per step when the specimen responds like its contact springs.
//!
//! Integral action (off unless set, `set_integral_gain`): the proportional servo needs a standing
//! error to move its walls at all, err = v k_sum dt / (alpha A), so a joint that dilates at a
//! steady rate is held off its target by that much (measured: +1.3% of sigma_n on a 20 deg
//! saw-tooth under CNL). With gain beta the servo also carries the velocity I, I += beta v_p
//! each step (v_p = G err, the proportional part), and moves its walls at v_p + I: in steady
//! dilation I takes over the velocity and the error goes to 0. Treating the specimen as a spring
//! of stiffness k_eff behind the walls' contacts (r = k_eff / k_sum <= 1), the error then obeys
//! e'' + r alpha e' + r alpha beta e = 0 (per step), damped at zeta = sqrt(r alpha / beta) / 2:
//! beta well below r alpha keeps the loop overdamped. I is clipped to +-v_max and cleared while
//! no wall contact carries load.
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
    /// Integral gain beta (0: off; see the module header) and the integral velocity I (m/s).
    #[serde(default)]
    pub integral_gain: f64,
    #[serde(default)]
    pub integral: f64,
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
            integral_gain: 0.0,
            integral: 0.0,
        })
    }

    /// Set the integral gain beta (>= 0 and < 1; 0 switches integral action off and clears it).
    pub fn set_integral_gain(&mut self, beta: f64) -> Result<()> {
        non_negative("servo.integral_gain", beta)?;
        if beta >= 1.0 {
            return Err(Error::invalid(
                "servo.integral_gain",
                format!("{beta} must be < 1 for stability"),
            ));
        }
        self.integral_gain = beta;
        if beta == 0.0 {
            self.integral = 0.0;
        }
        Ok(())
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
            let vp = self.gain * self.area / (ksum * dt) * err;
            if self.integral_gain > 0.0 {
                self.integral =
                    (self.integral + self.integral_gain * vp).clamp(-self.vmax, self.vmax);
            }
            vp + self.integral
        } else {
            self.integral = 0.0;
            if err > 0.0 {
                self.vmax // nothing touches yet: approach at full speed
            } else {
                0.0
            }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall pressing a spring of stiffness K (N/m per m of thickness) whose far end pushes
    /// towards the wall at the dilation velocity VD: the specimen a steadily dilating joint is
    /// to the servo. The wall's
    /// contacts are the spring, so k_sum = K (r = 1). Returns the stress error (target minus
    /// measured, Pa) after `steps` steps.
    fn follow_dilation(beta: f64, steps: usize) -> f64 {
        const K: f64 = 1e9;
        const AREA: f64 = 0.01;
        const DT: f64 = 1e-7;
        const VD: f64 = 1e-3;
        const TARGET: f64 = 1e6;
        let mut walls = vec![Wall::new([0.0, 0.0], [AREA, 0.0], [0.0; 2], 0, 0).unwrap()];
        let mut s = Servo::new(
            vec![0],
            1,
            [0.0, -1.0],
            AREA,
            TARGET,
            NormalMode::Cnl,
            0.5,
            1.0,
        )
        .unwrap();
        s.set_integral_gain(beta).unwrap();
        // Spring compression: the wall's travel along the servo direction plus the dilation,
        // starting at the target's.
        let mut squeeze = TARGET * AREA / K;
        for _ in 0..steps {
            walls[0].force = [0.0, K * squeeze]; // the spring pushes the wall up
            walls[0].stiffness_sum = K;
            s.update(&mut walls, DT);
            s.advance(DT);
            squeeze += (s.velocity + VD) * DT;
        }
        walls[0].force = [0.0, K * squeeze];
        s.update(&mut walls, DT);
        s.target - s.measured
    }

    #[test]
    fn a_proportional_servo_lags_a_dilation_and_the_integral_removes_it() {
        // Proportional only: the wall must retreat at VD, so v = G err = -VD with
        // G = alpha A / (K dt): err = -VD K dt / (alpha A) = -1e-3 1e9 1e-7 / (0.5 0.01) = -20 Pa,
        // the measured stress above the target (the steady state, reached as (1 - alpha)^n:
        // round-off after 2000 steps).
        let lag = follow_dilation(0.0, 2000);
        assert!((lag + 20.0).abs() < 1e-6, "{lag}");
        // With beta = 0.01 (r alpha / beta = 50: overdamped, the slow root ~beta per step) the
        // integral carries the velocity and the error decays as ~(1 - beta)^n: below 1e-9 of
        // the lag after 5000 steps (e^-50 ~ 2e-22, round-off aside).
        let held = follow_dilation(0.01, 5000);
        assert!(held.abs() < 1e-9 * 20.0, "{held}");
    }

    #[test]
    fn a_bad_integral_gain_is_refused() {
        let mut s =
            Servo::new(vec![0], 1, [0.0, -1.0], 1.0, 1.0, NormalMode::Cnl, 0.5, 1.0).unwrap();
        for bad in [-0.1, 1.0, f64::NAN, f64::INFINITY] {
            let err = s.set_integral_gain(bad).unwrap_err().to_string();
            assert!(err.contains("servo.integral_gain"), "{err}");
        }
        s.set_integral_gain(0.2).unwrap();
        s.integral = 0.5;
        s.set_integral_gain(0.0).unwrap();
        assert_eq!(s.integral, 0.0);
    }
}
