//! Result dicts for Python: contacts as numpy columns, a servo's state, the energy terms. Kept
//! out of world.rs so the binding stays a list of thin forwards.

use dem2d::World;
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::pairs_array;
use crate::errors::to_py;

/// Active particle-particle (or particle-wall) contacts as columns.
pub fn contacts_dict<'py>(py: Python<'py>, w: &World, walls: bool) -> PyResult<Bound<'py, PyDict>> {
    let v = if walls {
        w.wall_contacts()
    } else {
        w.particle_contacts()
    };
    let d = PyDict::new(py);
    d.set_item("a", v.a.into_pyarray(py))?;
    d.set_item("b", v.b.into_pyarray(py))?;
    d.set_item("law", v.law.into_pyarray(py))?;
    d.set_item("normal_force", v.normal.into_pyarray(py))?;
    d.set_item("shear_force", v.shear.into_pyarray(py))?;
    d.set_item("force", pairs_array(py, &v.force))?;
    d.set_item("point", pairs_array(py, &v.point))?;
    Ok(d)
}

/// One servo's state at its last update.
pub fn servo_dict<'py>(py: Python<'py>, w: &World, servo: usize) -> PyResult<Bound<'py, PyDict>> {
    let s = w.servo(servo).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("measured_stress", s.measured)?;
    d.set_item("target_stress", s.target)?;
    d.set_item("delta_n", s.delta_n)?;
    d.set_item("velocity", s.velocity)?;
    d.set_item("enabled", s.enabled)?;
    Ok(d)
}

/// Energy terms (J/m) as a dict of floats, with their balance.
pub fn energy_dict<'py>(py: Python<'py>, w: &World) -> PyResult<Bound<'py, PyDict>> {
    let e = w.energy_report();
    let d = PyDict::new(py);
    for (k, v) in [
        ("kinetic", e.kinetic),
        ("strain", e.strain),
        ("friction", e.friction),
        ("damping", e.damping),
        ("dashpot", e.dashpot),
        ("boundary", e.boundary),
        ("body", e.body),
        ("bond_break", e.bond_break),
        ("supplied", e.supplied),
        ("balance", e.balance()),
    ] {
        d.set_item(k, v)?;
    }
    Ok(d)
}

/// Wall end points as a (W, 2, 2) array: [wall, end, xy].
pub fn wall_segments<'py>(py: Python<'py>, w: &World) -> Bound<'py, numpy::PyArray3<f64>> {
    let flat: Vec<f64> = w
        .walls()
        .iter()
        .flat_map(|s| [s.p0[0], s.p0[1], s.p1[0], s.p1[1]])
        .collect();
    flat.into_pyarray(py)
        .reshape([w.walls().len(), 2, 2])
        .expect("4 values per wall")
}
