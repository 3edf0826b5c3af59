//! The world: particles, walls, servos, contact laws and contacts, and the parameters of the
//! time-step loop. This file holds the type and its constructor; the files beside it hold the
//! rest of its methods, one concern each: set-up of particles (`particles.rs`), laws
//! (`laws.rs`), walls and servos (`walls.rs`), joints (`joints.rs`) and bonds (`bonds.rs`); the
//! loop (`step.rs`, with the list rebuild in `rebuild.rs`), the crack log (`cracks.rs`), what
//! the laws do after each force pass (`after_pass.rs`), quasi-static steering (`equilibrium.rs`);
//! reading results (`output.rs`, `measure.rs`) and checkpoints (`checkpoint.rs`).

use serde::{Deserialize, Serialize};

use crate::contact::adjacency::Adjacency;
use crate::contact::assign::AssignRule;
use crate::contact::store::ContactList;
use crate::contact::Law;
use crate::cracks::Crack;
use crate::error::{Error, Result};
use crate::joints::Joints;
use crate::par::Pool;
use crate::particles::Particles;
use crate::servo::Servo;
use crate::walls::Wall;
use params::Params;
use tally::EnergyTally;

mod after_pass;
mod bonds;
pub mod checkpoint;
mod cracks;
mod equilibrium;
mod joints;
mod laws;
pub mod measure;
pub mod output;
pub mod params;
mod particles;
mod rebuild;
mod step;
pub mod tally;
mod walls;

#[derive(Serialize, Deserialize)]
pub struct World {
    pub(crate) particles: Particles,
    pub(crate) walls: Vec<Wall>,
    pub(crate) servos: Vec<Servo>,
    pub(crate) laws: Vec<Law>,
    pub(crate) law_names: Vec<String>,
    pub(crate) assign: AssignRule,
    /// Joints and each particle's recorded side of them (joint-side checking).
    pub(crate) joints: Joints,
    /// Particle-particle candidate contacts.
    pub(crate) pp: ContactList,
    /// Particle-wall candidate contacts.
    pub(crate) pw: ContactList,
    pub(crate) params: Params,
    pub(crate) time: f64,
    pub(crate) step: u64,
    /// Current time step (s).
    pub(crate) dt: f64,
    pub(crate) energy: EnergyTally,
    /// Largest squared particle displacement since the last list build.
    pub(crate) max_disp2: f64,
    /// Wall displacements at the last list build.
    pub(crate) wall_ref: Vec<[f64; 2]>,
    /// Set by any change that invalidates the candidate lists.
    pub(crate) dirty: bool,
    /// Number of neighbour-list builds so far (for diagnostics and benchmarks).
    pub(crate) rebuilds: u64,
    /// Active contacts at the last step (particle-particle, particle-wall).
    pub(crate) active: [usize; 2],
    /// Every bond failure so far, in the order they happened.
    pub(crate) cracks: Vec<Crack>,
    /// Bonds installed so far by [`World::install_bonds`].
    pub(crate) bonds_installed: u64,
    threads: usize,
    /// Whether any particle has an applied load; refreshed at the start of each cycle.
    #[serde(skip)]
    pub(crate) applied_loads: bool,
    #[serde(skip)]
    pub(crate) adj: Adjacency,
    /// Per-chunk buffers of the pair search, kept between rebuilds.
    #[serde(skip)]
    pub(crate) pair_bufs: Vec<Vec<[u32; 2]>>,
    #[serde(skip)]
    pub(crate) pool: Option<Pool>,
}

impl World {
    pub fn new(params: Params) -> Result<World> {
        params.validate()?;
        Ok(World {
            particles: Particles::default(),
            walls: Vec::new(),
            servos: Vec::new(),
            laws: Vec::new(),
            law_names: Vec::new(),
            assign: AssignRule::default(),
            joints: Joints::default(),
            pp: ContactList::default(),
            pw: ContactList::default(),
            params,
            time: 0.0,
            step: 0,
            dt: 0.0,
            energy: EnergyTally::default(),
            max_disp2: f64::INFINITY,
            wall_ref: Vec::new(),
            dirty: true,
            rebuilds: 0,
            active: [0, 0],
            cracks: Vec::new(),
            bonds_installed: 0,
            threads: 1,
            applied_loads: false,
            adj: Adjacency::default(),
            pair_bufs: Vec::new(),
            pool: None,
        })
    }

    /// The discs' arrays, read-only; the checked setters above and beside change them.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// The discs' arrays, unchecked: for tests and experiments that set a state by hand (a
    /// single velocity component, a NaN to see the blow-up guard trip). Call
    /// [`World::invalidate`] after moving discs or changing radii.
    pub fn particles_mut(&mut self) -> &mut Particles {
        &mut self.particles
    }

    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    pub fn servos(&self) -> &[Servo] {
        &self.servos
    }

    /// The defined laws, in definition order (a contact's law index points here).
    pub fn laws(&self) -> &[Law] {
        &self.laws
    }

    /// The laws' names, in the order of [`World::laws`].
    pub fn law_names(&self) -> &[String] {
        &self.law_names
    }

    /// Joints and each particle's recorded side of them.
    pub fn joints(&self) -> &Joints {
        &self.joints
    }

    /// Particle-particle candidate contacts.
    pub fn pp(&self) -> &ContactList {
        &self.pp
    }

    /// Particle-wall candidate contacts (body a is the wall).
    pub fn pw(&self) -> &ContactList {
        &self.pw
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps run so far.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// Time step of the last step (s); 0 before the first cycle under the automatic step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The energy terms accumulated so far.
    pub fn energy(&self) -> &EnergyTally {
        &self.energy
    }

    /// Neighbour-list builds so far.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// Active contacts at the last step (particle-particle, particle-wall).
    pub fn active(&self) -> [usize; 2] {
        self.active
    }

    /// Every bond failure so far, in the order they happened.
    pub fn cracks(&self) -> &[Crack] {
        &self.cracks
    }

    /// Bonds installed so far by [`World::install_bonds`].
    pub fn bonds_installed(&self) -> u64 {
        self.bonds_installed
    }

    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Number of worker threads for the parallel passes (1 = run on the calling thread).
    pub fn set_threads(&mut self, n: usize) -> Result<()> {
        if n == 0 || n > 1024 {
            return Err(Error::invalid(
                "threads",
                format!("{n} must be between 1 and 1024"),
            ));
        }
        if n != self.threads {
            self.pool = None;
        }
        self.threads = n;
        Ok(())
    }

    /// Mark the candidate lists stale (after positions, radii or walls were edited directly).
    pub fn invalidate(&mut self) {
        self.dirty = true;
    }

    pub fn set_params(&mut self, params: Params) -> Result<()> {
        params.validate()?;
        if !params.density_scaling && self.params.density_scaling {
            self.particles.reset_inertial_mass();
        }
        self.params = params;
        self.dirty = true;
        Ok(())
    }
}
