//! `jointlab._core.World`: the engine world seen from Python. Arrays go in and out as numpy;
//! every method converts and forwards, nothing more.

use dem2d::{fix, NormalMode, Param, Params, TimeStep, World};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict};
use pyo3_stub_gen::derive::{gen_stub_pyclass, gen_stub_pymethods};

use crate::arrays::{groups_or_zero, pairs_array, per_particle, points, vec1, xy_array};
use crate::bonds;
use crate::errors::{invalid, to_py};
use crate::{measure, views};

#[gen_stub_pyclass]
#[pyclass(module = "jointlab._core", name = "World")]
pub struct PyWorld {
    inner: World,
}

#[gen_stub_pymethods]
#[pymethods]
impl PyWorld {
    /// Build a world from disc centres (N, 2) in m, radii (N,) in m and density in kg/m^3
    /// (a number or one per disc; default 2650). `timestep=None` uses the automatic critical
    /// step times `safety`; a number fixes it (s).
    #[new]
    #[pyo3(signature = (positions, radii, density=None, groups=None, *, local_damping=0.7, gravity=(0.0, 0.0), timestep=None, safety=0.8, density_scaling=false, margin=None, threads=1))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        positions: PyReadonlyArray2<'_, f64>,
        radii: PyReadonlyArray1<'_, f64>,
        #[gen_stub(override_type(type_repr = "builtins.float | numpy.typing.NDArray[numpy.float64] | None", imports = ("builtins", "numpy", "numpy.typing")))]
        density: Option<&Bound<'_, PyAny>>,
        groups: Option<PyReadonlyArray1<'_, i64>>,
        local_damping: f64,
        gravity: (f64, f64),
        timestep: Option<f64>,
        safety: f64,
        density_scaling: bool,
        margin: Option<f64>,
        threads: usize,
    ) -> PyResult<Self> {
        let params = Params {
            local_damping,
            gravity: [gravity.0, gravity.1],
            timestep: match timestep {
                Some(dt) => TimeStep::Fixed(dt),
                None => TimeStep::Auto { safety },
            },
            density_scaling,
            margin,
            ..Params::default()
        };
        let mut inner = World::new(params).map_err(to_py)?;
        inner.set_threads(threads).map_err(to_py)?;
        let mut w = PyWorld { inner };
        w.add_particles(positions, radii, density, groups)?;
        Ok(w)
    }

    /// Add discs; returns the index of the first new one.
    #[pyo3(signature = (positions, radii, density=None, groups=None))]
    fn add_particles(
        &mut self,
        positions: PyReadonlyArray2<'_, f64>,
        radii: PyReadonlyArray1<'_, f64>,
        #[gen_stub(override_type(type_repr = "builtins.float | numpy.typing.NDArray[numpy.float64] | None", imports = ("builtins", "numpy", "numpy.typing")))]
        density: Option<&Bound<'_, PyAny>>,
        groups: Option<PyReadonlyArray1<'_, i64>>,
    ) -> PyResult<usize> {
        let (x, y) = points("positions", &positions)?;
        let r = vec1(&radii);
        let n = x.len();
        if r.len() != n {
            return Err(invalid(format!(
                "length mismatch: radii has {} entries, expected {n}",
                r.len()
            )));
        }
        let rho = match density {
            None => vec![2650.0; n],
            Some(d) => per_particle("density", d, n)?,
        };
        let g = groups_or_zero(groups, n)?;
        self.inner
            .add_particles(&x, &y, &r, &rho, &g)
            .map_err(to_py)
    }

    /// Define a named contact law of kind `kind` (see LAW_KINDS) with SI parameters (angles in
    /// radians, flags as True / False), e.g.
    /// `define_law("rock", "linear", kn=1e8, ks=5e7, fric=0.5)`. Returns its index.
    #[pyo3(signature = (name, kind, **params))]
    fn define_law(
        &mut self,
        name: &str,
        kind: &str,
        #[gen_stub(override_type(type_repr = "builtins.float | builtins.bool", imports = ("builtins")))]
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<u16> {
        let mut list: Vec<(String, Param)> = Vec::new();
        if let Some(d) = params {
            for (k, v) in d.iter() {
                let key: String = k.extract()?;
                // A Python bool is an int, so it is told apart first: flags cross as booleans.
                let val = if v.is_instance_of::<PyBool>() {
                    Param::Flag(v.extract()?)
                } else {
                    Param::Number(v.extract().map_err(|_| {
                        invalid(format!(
                            "{kind}.{key} must be a number (SI units, angles in radians) or a \
                             flag (True / False)"
                        ))
                    })?)
                };
                list.push((key, val));
            }
        }
        self.inner.define_law(name, kind, &list).map_err(to_py)
    }

    /// Law for particle-particle contacts that no group assignment matches.
    fn set_default_law(&mut self, name: &str) -> PyResult<()> {
        self.inner.set_default_law(name).map_err(to_py)
    }

    /// Contacts created from now on between groups a and b use law `name`.
    fn assign_law(&mut self, group_a: u32, group_b: u32, name: &str) -> PyResult<()> {
        self.inner.assign_law(group_a, group_b, name).map_err(to_py)
    }

    /// Add a wall segment from p0 to p1 whose contacts use law `law`; returns its index.
    #[pyo3(signature = (p0, p1, law, velocity=(0.0, 0.0), group=0))]
    fn add_wall(
        &mut self,
        p0: (f64, f64),
        p1: (f64, f64),
        law: &str,
        velocity: (f64, f64),
        group: u32,
    ) -> PyResult<usize> {
        self.inner
            .add_wall(
                [p0.0, p0.1],
                [p1.0, p1.1],
                [velocity.0, velocity.1],
                law,
                group,
            )
            .map_err(to_py)
    }

    /// Remove walls by index (their contacts go with them); the rest are renumbered in order.
    fn remove_walls(&mut self, walls: Vec<usize>) -> PyResult<()> {
        self.inner.remove_walls(&walls).map_err(to_py)
    }

    fn set_wall_velocity(&mut self, wall: usize, velocity: (f64, f64)) -> PyResult<()> {
        self.inner
            .set_wall_velocity(wall, [velocity.0, velocity.1])
            .map_err(to_py)
    }

    /// Add a stress servo moving `walls` along `direction` (the compressing direction) to hold
    /// `target_stress` (Pa, compression positive) over `area` (m; default: the walls' length).
    /// `k_cns` (Pa/m) switches from constant normal load to constant normal stiffness.
    #[pyo3(signature = (walls, direction, target_stress, *, area=None, gain=0.5, vmax=1.0, k_cns=None))]
    #[allow(clippy::too_many_arguments)]
    fn add_servo(
        &mut self,
        walls: Vec<usize>,
        direction: (f64, f64),
        target_stress: f64,
        area: Option<f64>,
        gain: f64,
        vmax: f64,
        k_cns: Option<f64>,
    ) -> PyResult<usize> {
        let mode = match k_cns {
            None => NormalMode::Cnl,
            Some(k_cns) => NormalMode::Cns { k_cns },
        };
        self.inner
            .add_servo(
                walls,
                [direction.0, direction.1],
                target_stress,
                area,
                mode,
                gain,
                vmax,
            )
            .map_err(to_py)
    }

    /// The servo's state at its last update: measured and target stress (Pa), delta_n (m,
    /// dilation positive), velocity (m/s), enabled.
    #[gen_stub(override_return_type(type_repr = "dict[builtins.str, typing.Any]", imports = ("builtins", "typing")))]
    fn servo<'py>(&self, py: Python<'py>, servo: usize) -> PyResult<Bound<'py, PyDict>> {
        views::servo_dict(py, &self.inner, servo)
    }

    fn set_servo_target(&mut self, servo: usize, target_stress: f64) -> PyResult<()> {
        self.inner
            .set_servo_target(servo, target_stress)
            .map_err(to_py)
    }

    fn set_servo_enabled(&mut self, servo: usize, enabled: bool) -> PyResult<()> {
        self.inner.set_servo_enabled(servo, enabled).map_err(to_py)
    }

    /// Remove a servo (the later ones' indices move down by one); its walls keep their last
    /// velocity, so set it to zero to hold them.
    fn remove_servo(&mut self, servo: usize) -> PyResult<()> {
        self.inner.remove_servo(servo).map(|_| ()).map_err(to_py)
    }

    /// Set a servo's integral gain beta (0 <= beta < 1; 0, the default, is PFC's proportional
    /// servo): it then also carries a velocity I += beta v_p each step, which removes the
    /// standing error of a steady dilation (docs/engine.md, "Walls and servos").
    fn set_servo_integral_gain(&mut self, servo: usize, beta: f64) -> PyResult<()> {
        self.inner
            .set_servo_integral_gain(servo, beta)
            .map_err(to_py)
    }

    /// Make the walls' current position the reference of delta_n (e.g. when shearing starts).
    fn reset_servo_reference(&mut self, servo: usize) -> PyResult<()> {
        self.inner.reset_servo_reference(servo).map_err(to_py)
    }

    /// Run `steps` time steps with the GIL released.
    fn cycle(&mut self, py: Python<'_>, steps: u64) -> PyResult<()> {
        let inner = &mut self.inner;
        py.detach(|| inner.cycle(steps)).map_err(to_py)
    }

    /// Choose the time step: a fixed `timestep` (s), or None for the automatic critical step
    /// times `safety`. Takes effect at the next step.
    #[pyo3(signature = (timestep=None, safety=0.8))]
    fn set_timestep(&mut self, timestep: Option<f64>, safety: f64) -> PyResult<()> {
        let mut params = self.inner.params().clone();
        params.timestep = match timestep {
            Some(dt) => TimeStep::Fixed(dt),
            None => TimeStep::Auto { safety },
        };
        self.inner.set_params(params).map_err(to_py)
    }

    /// Cycle until the equilibrium ratio (mean unbalanced force / mean contact normal force,
    /// wall contacts included) is below `ratio`, looking every `check` steps, after at least
    /// `min_steps` and at most `max_steps`; the GIL is released. Returns (steps, ratio).
    #[pyo3(signature = (max_steps, ratio, *, check=250, min_steps=0))]
    fn cycle_until(
        &mut self,
        py: Python<'_>,
        max_steps: u64,
        ratio: f64,
        check: u64,
        min_steps: u64,
    ) -> PyResult<(u64, f64)> {
        let inner = &mut self.inner;
        py.detach(|| inner.cycle_until(max_steps, ratio, check, min_steps))
            .map_err(to_py)
    }

    /// The equilibrium ratio of `cycle_until` at the last step.
    fn equilibrium_ratio(&self) -> f64 {
        self.inner.equilibrium_ratio()
    }

    /// Active contacts per disc as two uint32 arrays: (with discs, with walls).
    fn contact_counts<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<u32>>, Bound<'py, PyArray1<u32>>) {
        let (pp, pw) = self.inner.contact_counts();
        (pp.into_pyarray(py), pw.into_pyarray(py))
    }

    /// Local damping coefficient (0 <= alpha < 1) from the next step on.
    fn set_local_damping(&mut self, alpha: f64) -> PyResult<()> {
        self.inner.set_local_damping(alpha).map_err(to_py)
    }

    /// Density scaling on (dt = 1, masses from the stiffness) or off (true masses back).
    fn set_density_scaling(&mut self, on: bool) -> PyResult<()> {
        self.inner.set_density_scaling(on).map_err(to_py)
    }

    #[getter]
    fn threads(&self) -> usize {
        self.inner.threads()
    }

    #[setter]
    fn set_threads(&mut self, n: usize) -> PyResult<()> {
        self.inner.set_threads(n).map_err(to_py)
    }

    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    #[getter]
    fn step(&self) -> u64 {
        self.inner.step()
    }

    /// Time step of the last step (s); 0 before the first cycle under the automatic step.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    #[getter]
    fn rebuilds(&self) -> u64 {
        self.inner.rebuilds()
    }

    fn __len__(&self) -> usize {
        self.inner.particles().len()
    }

    #[getter]
    fn num_walls(&self) -> usize {
        self.inner.walls().len()
    }

    /// Active contacts (particle-particle, particle-wall) at the last step.
    #[getter]
    fn active_contacts(&self) -> (usize, usize) {
        (self.inner.active()[0], self.inner.active()[1])
    }

    /// Candidate contacts held by the neighbour lists (particle-particle, particle-wall),
    /// touching or within the Verlet margin.
    #[getter]
    fn candidate_contacts(&self) -> (usize, usize) {
        (self.inner.pp().len(), self.inner.pw().len())
    }

    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        xy_array(py, &self.inner.particles().x, &self.inner.particles().y)
    }

    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        xy_array(py, &self.inner.particles().vx, &self.inner.particles().vy)
    }

    /// Resultant force on each disc at the last step (contacts, gravity and applied; N/m).
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        xy_array(py, &self.inner.particles().fx, &self.inner.particles().fy)
    }

    #[getter]
    fn angular_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.particles().w.clone().into_pyarray(py)
    }

    #[getter]
    fn rotations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.particles().theta.clone().into_pyarray(py)
    }

    #[getter]
    fn moments<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.particles().moment.clone().into_pyarray(py)
    }

    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.particles().r.clone().into_pyarray(py)
    }

    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.particles().m.clone().into_pyarray(py)
    }

    #[getter]
    fn groups<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        self.inner.particles().group.clone().into_pyarray(py)
    }

    fn set_velocities(&mut self, velocities: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        let (vx, vy) = points("velocities", &velocities)?;
        self.inner.set_velocities(vx, vy).map_err(to_py)
    }

    /// Move every disc to the given (N, 2) centres (m); contacts keep their state.
    fn set_positions(&mut self, positions: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        let (x, y) = points("positions", &positions)?;
        self.inner.set_positions(&x, &y).map_err(to_py)
    }

    /// Change every disc's radius (m), keeping its density.
    fn set_radii(&mut self, radii: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        self.inner.set_radii(&vec1(&radii)).map_err(to_py)
    }

    fn set_angular_velocities(&mut self, w: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        self.inner.set_angular_velocities(vec1(&w)).map_err(to_py)
    }

    /// Fix or free degrees of freedom of the given discs. A fixed degree keeps its current
    /// velocity whatever the forces.
    #[pyo3(signature = (indices, x=true, y=true, rotation=true))]
    fn fix(&mut self, indices: Vec<usize>, x: bool, y: bool, rotation: bool) -> PyResult<()> {
        let bits = ((x as u8) * fix::X) | ((y as u8) * fix::Y) | ((rotation as u8) * fix::ROT);
        self.inner.fix(&indices, bits).map_err(to_py)
    }

    /// Set a constant applied force (N/m) and moment on disc `index`.
    #[pyo3(signature = (index, force, moment=0.0))]
    fn set_applied_load(&mut self, index: usize, force: (f64, f64), moment: f64) -> PyResult<()> {
        self.inner
            .set_applied_load(index, [force.0, force.1], moment)
            .map_err(to_py)
    }

    /// Wall end points, shape (W, 2, 2): [wall, end, xy].
    #[getter]
    fn wall_segments<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray3<f64>> {
        views::wall_segments(py, &self.inner)
    }

    /// Force of the particles on each wall at the last step (N/m), shape (W, 2).
    #[getter]
    fn wall_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<[f64; 2]> = self.inner.walls().iter().map(|w| w.force).collect();
        pairs_array(py, &v)
    }

    /// Wall displacements since creation (m), shape (W, 2).
    #[getter]
    fn wall_displacements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<[f64; 2]> = self.inner.walls().iter().map(|w| w.displacement).collect();
        pairs_array(py, &v)
    }

    #[getter]
    fn wall_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<[f64; 2]> = self.inner.walls().iter().map(|w| w.velocity).collect();
        pairs_array(py, &v)
    }

    /// Active particle-particle contacts (or, with `walls=True`, particle-wall contacts, where
    /// `a` is the wall index) as a dict of arrays: a, b, law, normal_force (compression
    /// positive), shear_force, force (on b, (M, 2)), point ((M, 2)).
    #[pyo3(signature = (walls=false))]
    #[gen_stub(override_return_type(type_repr = "dict[builtins.str, numpy.typing.NDArray[typing.Any]]", imports = ("builtins", "numpy.typing", "typing")))]
    fn contacts<'py>(&self, py: Python<'py>, walls: bool) -> PyResult<Bound<'py, PyDict>> {
        views::contacts_dict(py, &self.inner, walls)
    }

    /// Add a joint along `polyline` ((N, 2) array, m) whose contacts use the smooth_joint law
    /// `law`; every particle records its side now. Returns the joint's index.
    fn add_joint(&mut self, polyline: PyReadonlyArray2<'_, f64>, law: &str) -> PyResult<usize> {
        let (x, y) = points("polyline", &polyline)?;
        let pts: Vec<[f64; 2]> = x.into_iter().zip(y).map(|(a, b)| [a, b]).collect();
        self.inner.add_joint(&pts, law).map_err(to_py)
    }

    /// Scale the sections of joint `joint`'s contacts so that those carrying load now add up to
    /// its length (the polyline's arc length); later contacts across it get the same factor.
    /// Returns the factor (docs/models/smooth_joint.md, "Sections").
    fn normalize_joint_sections(&mut self, joint: usize) -> PyResult<f64> {
        self.inner.normalize_joint_sections(joint).map_err(to_py)
    }

    /// Take the particles' present positions as joint `joint`'s unloaded surfaces: contacts
    /// across it start again from them, unloaded, and in the geometric closure a pair's closure
    /// is its discs' approach along the joint normal since then (docs/models/smooth_joint.md,
    /// "Reference surfaces").
    fn set_joint_reference(&mut self, joint: usize) -> PyResult<()> {
        self.inner.set_joint_reference(joint).map_err(to_py)
    }

    /// The reference positions of joint `joint` ((N, 2) array, m, one row per particle; no rows
    /// when it has none: `set_joint_reference`).
    fn joint_reference<'py>(
        &self,
        py: Python<'py>,
        joint: usize,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let r = self.inner.joint_reference(joint).map_err(to_py)?;
        Ok(pairs_array(py, r))
    }

    /// The section factor of joint `joint` (1 until normalised).
    fn joint_section_scale(&self, joint: usize) -> PyResult<f64> {
        self.inner.joint_section_scale(joint).map_err(to_py)
    }

    /// Per particle, bit j set when it is recorded on side 2 (left of the polyline's direction,
    /// above a profile given left to right) of joint j.
    #[getter]
    fn joint_sides<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        self.inner.joint_sides().to_vec().into_pyarray(py)
    }

    /// Joint-side checking for contacts formed from now on (on by default).
    #[getter]
    fn joint_side_checking(&self) -> bool {
        self.inner.joint_side_checking()
    }

    #[setter]
    fn set_joint_side_checking(&mut self, on: bool) {
        self.inner.set_joint_side_checking(on)
    }

    /// What the active contacts across joint `joint` carry, as a dict: force_x, force_y (on the
    /// side-2 particles by side 1, N/m), normal (compression positive) and shear (along the
    /// polyline's direction) in each contact's joint frame, and counts contacts, smooth, other
    /// (not the joint's law: interlocking), bonded. Open smooth joints are not counted.
    #[gen_stub(override_return_type(type_repr = "dict[builtins.str, typing.Any]", imports = ("builtins", "typing")))]
    fn joint_contact_sum<'py>(
        &self,
        py: Python<'py>,
        joint: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        measure::joint_sum_dict(py, &self.inner, joint)
    }

    /// Potyondy & Cundall measurement circles of `radius` (m) at `centres` ((N, 2), m): a dict
    /// of arrays, one entry per circle: sxx, syy, sxy (Pa, compression positive), porosity,
    /// coordination (contacts per particle) and count (particles with centres inside).
    #[gen_stub(override_return_type(type_repr = "dict[builtins.str, numpy.typing.NDArray[typing.Any]]", imports = ("builtins", "numpy.typing", "typing")))]
    fn measure_stress<'py>(
        &self,
        py: Python<'py>,
        centres: PyReadonlyArray2<'_, f64>,
        radius: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        measure::stress_dict(py, &self.inner, &centres, radius)
    }

    /// Bond every particle-particle contact of law `law` (a linear_pbond law, or a smooth_joint
    /// law: a bonded joint) whose surface gap is at most `gap_tolerance` (m). Returns the number
    /// of bonds installed.
    #[pyo3(signature = (law, gap_tolerance=0.0))]
    fn install_bonds(&mut self, law: &str, gap_tolerance: f64) -> PyResult<usize> {
        self.inner.install_bonds(law, gap_tolerance).map_err(to_py)
    }

    /// Cracks logged so far by mode: (tension, shear). Cheap: no arrays are built.
    fn crack_counts(&self) -> (usize, usize) {
        bonds::crack_counts(&self.inner)
    }

    /// (intact, installed): bonds intact now and bonds installed so far.
    fn bond_counts(&self) -> (usize, u64) {
        self.inner.bond_counts()
    }

    /// The crack log, one entry per bond failure, as a dict of arrays: time, step, x, y, mode
    /// (0 tension, 1 shear), a, b, width (2R, m), normal_stress (Pa, compression positive),
    /// shear_stress (Pa).
    #[gen_stub(override_return_type(type_repr = "dict[builtins.str, numpy.typing.NDArray[typing.Any]]", imports = ("builtins", "numpy.typing", "typing")))]
    fn cracks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        bonds::cracks_dict(py, &self.inner)
    }

    /// Energy terms (J/m): kinetic, strain, friction, damping, dashpot (dissipated), boundary
    /// and body (work done on the particles by walls and gravity), balance.
    #[gen_stub(override_return_type(type_repr = "dict[builtins.str, builtins.float]", imports = ("builtins")))]
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        views::energy_dict(py, &self.inner)
    }

    /// Mean number of active contacts per particle.
    fn contacts_per_particle(&self) -> f64 {
        self.inner.contacts_per_particle()
    }

    /// Hash of positions and velocities: equal means bitwise-equal kinematic state.
    fn state_checksum(&self) -> u64 {
        self.inner.state_checksum()
    }

    /// Write a checkpoint atomically.
    fn save(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let inner = &self.inner;
        py.detach(|| inner.save(&path)).map_err(to_py)
    }

    /// Read a checkpoint written by `save`.
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let inner = py.detach(|| World::load(&path)).map_err(to_py)?;
        Ok(PyWorld { inner })
    }

    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let b = self.inner.to_bytes().map_err(to_py)?;
        Ok(PyBytes::new(py, &b))
    }

    #[staticmethod]
    fn from_bytes(#[gen_stub(override_type(type_repr = "bytes"))] data: &[u8]) -> PyResult<Self> {
        Ok(PyWorld {
            inner: World::from_bytes(data).map_err(to_py)?,
        })
    }

    /// Pickling (Dask ships worlds between processes) goes through the checkpoint format.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let py = slf.py();
        let cls = slf.get_type().getattr("from_bytes")?;
        let bytes = slf.borrow().to_bytes(py)?;
        Ok((cls, (bytes,)))
    }

    fn __repr__(&self) -> String {
        format!(
            "World({} particles, {} walls, {} laws, step {}, t = {:.6e} s)",
            self.inner.particles().len(),
            self.inner.walls().len(),
            self.inner.laws().len(),
            self.inner.step(),
            self.inner.time()
        )
    }
}
