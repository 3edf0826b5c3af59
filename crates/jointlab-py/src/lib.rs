//! Thin PyO3 bindings of the dem2d engine: type and error conversion only, no physics.

use pyo3::prelude::*;

mod arrays;
mod bonds;
mod errors;
mod measure;
mod views;
mod world;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<world::PyWorld>()?;
    errors::register(m)?;
    m.add("LAW_KINDS", dem2d::LAW_KINDS.to_vec())?;
    m.add(
        "CHECKPOINT_FORMAT_VERSION",
        dem2d::checkpoint::FORMAT_VERSION,
    )?;
    m.add("PARALLEL", dem2d::PARALLEL)?;
    Ok(())
}

// The module's docstring and constants, for the type stub (`src/bin/stub_gen.rs`).
pyo3_stub_gen::module_doc!(
    "jointlab._core",
    "The compiled dem2d engine (crates/jointlab-py). Everything is SI: m, kg, s, rad, N per \
     metre of out-of-plane thickness (discs are cylinders of t = 1 m); normal forces are \
     compression positive."
);
pyo3_stub_gen::module_variable!("jointlab._core", "LAW_KINDS", Vec<String>);
pyo3_stub_gen::module_variable!("jointlab._core", "CHECKPOINT_FORMAT_VERSION", u32);
pyo3_stub_gen::module_variable!("jointlab._core", "PARALLEL", bool);

/// What the stub generator needs, from the bindings' registrations and the repository's
/// pyproject.toml (two levels above this crate), which names the module and its source folder.
pub fn stub_info() -> pyo3_stub_gen::Result<pyo3_stub_gen::StubInfo> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    pyo3_stub_gen::StubInfo::from_pyproject_toml(root.join("pyproject.toml"))
}
