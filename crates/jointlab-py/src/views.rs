//! Result dicts for Python: contacts as numpy columns, a servo's state, the energy terms. Kept
//! out of world.rs so the binding stays a list of thin forwards.

use dem2d::World;
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{pairs_array, points, vec1};
use crate::errors::invalid;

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
    let s = w
        .servos
        .get(servo)
        .ok_or_else(|| invalid(format!("servo index {servo} out of range")))?;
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
        .walls
        .iter()
        .flat_map(|s| [s.p0[0], s.p0[1], s.p1[0], s.p1[1]])
        .collect();
    flat.into_pyarray(py)
        .reshape([w.walls.len(), 2, 2])
        .expect("4 values per wall")
}

/// Angular velocities from Python, one finite value per disc.
pub fn checked_angular_velocities(
    w: &numpy::PyReadonlyArray1<'_, f64>,
    n: usize,
) -> PyResult<Vec<f64>> {
    let w = vec1(w);
    if w.len() != n {
        return Err(invalid(format!(
            "length mismatch: angular velocities has {} entries, expected {n}",
            w.len()
        )));
    }
    if let Some(i) = w.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!("angular_velocities[{i}] is not finite")));
    }
    Ok(w)
}

/// Velocities from Python, shape (n, 2), every value finite.
pub fn checked_velocities(
    v: &numpy::PyReadonlyArray2<'_, f64>,
    n: usize,
) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let (vx, vy) = points("velocities", v)?;
    if vx.len() != n {
        return Err(invalid(format!(
            "length mismatch: velocities has {} rows, expected {n}",
            vx.len()
        )));
    }
    if let Some(i) = (0..n).find(|&i| !(vx[i].is_finite() && vy[i].is_finite())) {
        return Err(invalid(format!("velocities[{i}] is not finite")));
    }
    Ok((vx, vy))
}
