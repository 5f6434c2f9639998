//! The `arbor` Python package's own tests (python/tests, pytest), run from here so the one
//! test command runs them: the wheel is built by `pip install ./python` (maturin, into the same
//! target folder, release profile, so it reuses this build) into the venv of tests/pyenv, then
//! pytest runs with this build's run-tree to compare against.

use crate::pyenv;

use std::process::Command;

#[test]
fn python_package_tests_pass() {
    let py = pyenv::python();
    pyenv::install_wheel(py);
    let out = Command::new(py)
        .args([
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "python/tests",
        ])
        .env("ARBOR_RUN_TREE", env!("CARGO_BIN_EXE_run-tree"))
        .output()
        .expect("pytest runs");
    println!("{}", String::from_utf8_lossy(&out.stdout));
    assert!(
        out.status.success(),
        "pytest python/tests:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
