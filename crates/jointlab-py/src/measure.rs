//! Measurements seen from Python: the cross-joint contact sum and the
//! measurement-circle stresses as dicts. `World`'s methods forward here so that world.rs stays
//! a list of thin forwards; the physics and sign conventions live in dem2d's world/measure.rs.

use dem2d::World;
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::points;
use crate::errors::to_py;

/// `World.joint_contact_sum`: floats force_x, force_y, normal, shear (N/m) and ints contacts,
/// smooth, other, bonded.
pub fn joint_sum_dict<'py>(
    py: Python<'py>,
    w: &World,
    joint: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let s = w.joint_contact_sum(joint).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("force_x", s.force[0])?;
    d.set_item("force_y", s.force[1])?;
    d.set_item("normal", s.normal)?;
    d.set_item("shear", s.shear)?;
    d.set_item("contacts", s.contacts)?;
    d.set_item("smooth", s.smooth)?;
    d.set_item("other", s.other)?;
    d.set_item("bonded", s.bonded)?;
    Ok(d)
}

/// `World.measure_stress`: one entry per circle in float arrays sxx, syy, sxy (Pa, compression
/// positive), porosity, coordination and an int array count. The GIL is released meanwhile.
pub fn stress_dict<'py>(
    py: Python<'py>,
    w: &World,
    centres: &PyReadonlyArray2<'_, f64>,
    radius: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (x, y) = points("centres", centres)?;
    let c: Vec<[f64; 2]> = x.into_iter().zip(y).map(|(a, b)| [a, b]).collect();
    let out = py.detach(|| w.measure_stress(&c, radius)).map_err(to_py)?;
    let col = |f: fn(&dem2d::MeasureOut) -> f64| out.iter().map(f).collect::<Vec<f64>>();
    let d = PyDict::new(py);
    d.set_item("sxx", col(|m| m.sxx).into_pyarray(py))?;
    d.set_item("syy", col(|m| m.syy).into_pyarray(py))?;
    d.set_item("sxy", col(|m| m.sxy).into_pyarray(py))?;
    d.set_item("porosity", col(|m| m.porosity).into_pyarray(py))?;
    d.set_item("coordination", col(|m| m.coordination).into_pyarray(py))?;
    let count: Vec<u64> = out.iter().map(|m| m.count as u64).collect();
    d.set_item("count", count.into_pyarray(py))?;
    Ok(d)
}
