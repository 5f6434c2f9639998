//! The Pythons the tests use, each a venv made once under target/: ci-python from
//! python/requirements-ci.txt (pyarrow and numpy to open recordings as LeRobot does; gymnasium,
//! pytest and Ray for the `arbor` package's own tests), and robosuite-python from
//! python/requirements-robosuite.txt (robosuite's own Stack, which needs numpy < 2).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// What the venv must import for the requirements to count as installed.
const PROBE: &str = "import pyarrow, numpy, gymnasium, pytest, ray";

fn imports(python: &Path, probe: &str) -> bool {
    Command::new(python)
        .args(["-c", probe])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn venv_dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join(name)
}

/// The Python of venv `target/<name>`, made once with `requirements` installed until `probe`
/// imports.
fn venv(name: &str, requirements: &str, probe: &str) -> PathBuf {
    let dir = venv_dir(name);
    let py = dir.join("bin/python");
    if !imports(&py, probe) {
        let ok = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&dir)
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "cannot create a venv at {}", dir.display());
        let out = Command::new(&py)
            .args(["-m", "pip", "install", "-q", "-r", requirements])
            .output()
            .expect("pip runs");
        assert!(
            out.status.success(),
            "pip install -r {requirements}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    py
}

/// The venv's Python, with python/requirements-ci.txt installed.
pub fn python() -> &'static Path {
    static PY: OnceLock<PathBuf> = OnceLock::new();
    PY.get_or_init(|| venv("ci-python", "python/requirements-ci.txt", PROBE))
}

/// robosuite's venv (python/requirements-robosuite.txt: robosuite 1.5.2, MuJoCo 3.3.7, numpy < 2)
/// with this build's `arbor` wheel installed.
#[allow(dead_code)]
pub fn robosuite_python() -> &'static Path {
    static PY: OnceLock<PathBuf> = OnceLock::new();
    PY.get_or_init(|| {
        let py = venv(
            "robosuite-python",
            "python/requirements-robosuite.txt",
            "import robosuite, mujoco",
        );
        install_wheel(&py);
        py
    })
}

/// Installs this build's `arbor` wheel into the venv of `py` (maturin builds it into the same
/// target folder, release profile, so it reuses this build). One at a time: two tests
/// installing into their venvs at once would build the wheel into the same folders together.
pub fn install_wheel(py: &Path) {
    static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let out = Command::new(py)
        .args([
            "-m",
            "pip",
            "install",
            "-q",
            "--force-reinstall",
            "--no-deps",
            "./python",
        ])
        .output()
        .expect("pip runs");
    assert!(
        out.status.success(),
        "pip install ./python: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The ROS 2 peer's venv (python/requirements-ros2.txt: Cyclone DDS's Python binding, rosbags).
#[allow(dead_code)]
pub fn ros2_python() -> &'static Path {
    static PY: OnceLock<PathBuf> = OnceLock::new();
    PY.get_or_init(|| {
        venv(
            "ros2-python",
            "python/requirements-ros2.txt",
            "import cyclonedds, rosbags, numpy",
        )
    })
}
