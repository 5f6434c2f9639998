//! The Python the tests use: a venv made once in target/ci-python from
//! python/requirements-ci.txt (pyarrow and numpy to open recordings as LeRobot does; gymnasium,
//! pytest and Ray for the `arbor` package's own tests).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// What the venv must import for the requirements to count as installed.
const PROBE: &str = "import pyarrow, numpy, gymnasium, pytest, ray";

fn imports(python: &Path) -> bool {
    Command::new(python)
        .args(["-c", PROBE])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn venv() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target/ci-python")
}

/// The venv's Python, with python/requirements-ci.txt installed.
pub fn python() -> &'static Path {
    static PY: OnceLock<PathBuf> = OnceLock::new();
    PY.get_or_init(|| {
        let py = venv().join("bin/python");
        if !imports(&py) {
            let ok = Command::new("python3")
                .args(["-m", "venv"])
                .arg(venv())
                .status()
                .is_ok_and(|s| s.success());
            assert!(ok, "cannot create a venv at {}", venv().display());
            let out = Command::new(&py)
                .args([
                    "-m",
                    "pip",
                    "install",
                    "-q",
                    "-r",
                    "python/requirements-ci.txt",
                ])
                .output()
                .expect("pip runs");
            assert!(
                out.status.success(),
                "pip install -r python/requirements-ci.txt: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        py
    })
}
