//! Bonds and cracks seen from Python: the crack log as a dict of numpy arrays, counts by mode.

use dem2d::{CrackMode, World};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The crack log as columns: time (s), step, x, y (m), mode (0 tension, 1 shear), a, b,
/// width (m), normal_stress (Pa, compression positive), shear_stress (Pa).
pub fn cracks_dict<'py>(py: Python<'py>, w: &World) -> PyResult<Bound<'py, PyDict>> {
    let c = w.cracks();
    let col = |f: fn(&dem2d::Crack) -> f64| c.iter().map(f).collect::<Vec<f64>>();
    let d = PyDict::new(py);
    d.set_item("time", col(|k| k.time).into_pyarray(py))?;
    let step: Vec<u64> = c.iter().map(|k| k.step).collect();
    d.set_item("step", step.into_pyarray(py))?;
    d.set_item("x", col(|k| k.point[0]).into_pyarray(py))?;
    d.set_item("y", col(|k| k.point[1]).into_pyarray(py))?;
    let mode: Vec<u8> = c
        .iter()
        .map(|k| match k.mode {
            CrackMode::Tension => 0,
            CrackMode::Shear => 1,
        })
        .collect();
    d.set_item("mode", mode.into_pyarray(py))?;
    let a: Vec<u32> = c.iter().map(|k| k.a).collect();
    let b: Vec<u32> = c.iter().map(|k| k.b).collect();
    d.set_item("a", a.into_pyarray(py))?;
    d.set_item("b", b.into_pyarray(py))?;
    d.set_item("width", col(|k| k.width).into_pyarray(py))?;
    d.set_item("normal_stress", col(|k| k.normal_stress).into_pyarray(py))?;
    d.set_item("shear_stress", col(|k| k.shear_stress).into_pyarray(py))?;
    Ok(d)
}

/// Cracks logged so far by mode: (tension, shear).
pub fn crack_counts(w: &World) -> (usize, usize) {
    let t = w
        .cracks()
        .iter()
        .filter(|c| c.mode == CrackMode::Tension)
        .count();
    (t, w.cracks().len() - t)
}
