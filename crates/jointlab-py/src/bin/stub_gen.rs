//! Writes the type stub of the compiled module, python/jointlab/_core.pyi, from the bindings'
//! own signatures, types and doc comments (pyo3-stub-gen). Run it after changing the bindings:
//! `cargo run -p jointlab-py --bin stub_gen`; tests/test_core_stub.py checks that the stub is
//! the compiled module's.

use std::fs;
use std::path::Path;

fn main() -> pyo3_stub_gen::Result<()> {
    _core::stub_info()?.generate()?;
    // pyo3-stub-gen writes a mixed project's module as a package stub, _core/__init__.pyi; the
    // module is one file, _core.abi3.so, so its stub is the file beside it.
    let python = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../python/jointlab");
    fs::rename(python.join("_core/__init__.pyi"), python.join("_core.pyi"))?;
    fs::remove_dir(python.join("_core"))?;
    Ok(())
}
