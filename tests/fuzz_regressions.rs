//! Every crash, hang or huge allocation the fuzzers found (fuzz/, docs/fuzzing.md), kept as a
//! test: the loader must answer with an error (or load), never panic, hang or run out of memory.

use std::path::{Path, PathBuf};

use arbor::bt::{Loader, ManualClock, Registry};

/// A fresh folder for one test's files.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("arbor-fuzz-regr-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// tree: `include: [/dev/zero]` passed the size check (a device has length 0) and was then read
/// to the end, which never comes: 256 MB in a quarter of a second, then out of memory.
#[cfg(unix)]
#[test]
fn an_include_of_an_endless_device_is_refused_at_the_size_limit() {
    let r: Registry<ManualClock> = Registry::new();
    let src = "version: 1\ninclude: [/dev/zero]\ntree:\n  always_success: {}\n";
    let e = Loader::new(&r)
        .plan_str("fuzz.yaml", src)
        .expect_err("/dev/zero is no tree file")
        .to_string();
    assert!(
        e.contains("fuzz.yaml:2:")
            && e.contains("included file `/dev/zero` has more than 4194304 bytes"),
        "{e}"
    );
}

/// onnx: models/hit.onnx with an index of its GatherND (the observation's `obs[:, idx]`) moved
/// out of range loaded, then tract's `assertion failed: index < dim` panicked on the first
/// run, taking the episode's thread and the whole run down with it.
#[test]
fn a_gathernd_index_out_of_range_fails_the_policy_not_the_run() {
    let dir = scratch("gathernd");
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut onnx = std::fs::read(models.join("hit.onnx")).unwrap();
    // `val_6`, the int64 indices [8, 9, 10, 11]: 9 becomes 127 (the observation has 12).
    let at = onnx
        .windows(7)
        .position(|w| w == b"B\x05val_6")
        .expect("hit.onnx names its GatherND indices val_6");
    let nine = at + 7 + 2 + 8;
    assert_eq!(onnx[nine..nine + 8], 9i64.to_le_bytes());
    onnx[nine] = 127;
    std::fs::write(dir.join("hit.onnx"), &onnx).unwrap();
    std::fs::copy(models.join("hit.onnx.data"), dir.join("hit.onnx.data")).unwrap();
    let policy = std::sync::Arc::new(
        arbor::learn::OnnxPolicy::load(&dir.join("hit.onnx"), 12, "observation", 4, "action")
            .expect("the model still loads: its indices are only used when it runs"),
    );
    let mut session = policy.session().unwrap();
    let e = session
        .run(&[0.0; 12])
        .expect_err("an index out of range")
        .to_string();
    assert!(
        e.contains("hit.onnx: tract failed running the model (it panicked: "),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
