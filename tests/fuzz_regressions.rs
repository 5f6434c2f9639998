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

/// scene: `scene: /dev/zero` (a base scene, or the tree's `world.scene`) was read to the end
/// before the 1 MiB check, which never comes: out of memory. Found with a hand-written input
/// through the scene target, the include case's twin.
#[cfg(unix)]
#[test]
fn a_base_scene_that_never_ends_is_refused_at_the_size_limit() {
    let dir = scratch("scene-zero");
    std::fs::write(dir.join("s.yaml"), "scene: /dev/zero\n").unwrap();
    let tree = format!(
        "version: 1\ntask: stack\nworld: {{ scene: {:?} }}\ntree:\n  always_success: {{}}\n",
        dir.join("s.yaml").display().to_string()
    );
    let r = arbor::skills::arm_registry();
    let plan = Loader::new(&r).plan_str("fuzz.yaml", &tree).unwrap();
    let e = match arbor::run::arm_scene(&plan, &[]) {
        Ok(_) => panic!("/dev/zero is no scene"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("/dev/zero: scene file has more than 1048576 bytes"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Loads `bytes` as `<name>.onnx` (beside a copy of `models/<sidecar>` if given) for 12 or 5
/// observation floats and 4 action floats, and returns the error.
fn onnx_error(name: &str, bytes: &[u8], inputs: usize, sidecar: Option<&str>) -> String {
    let dir = scratch(name);
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    if let Some(s) = sidecar {
        std::fs::copy(models.join(s), dir.join(s)).unwrap();
    }
    let file = dir.join(format!("{name}.onnx"));
    std::fs::write(&file, bytes).unwrap();
    let e = match arbor::learn::OnnxPolicy::load(&file, inputs, "observation", 4, "action") {
        Ok(_) => panic!("{name}.onnx loaded"),
        Err(e) => e.to_string(),
    };
    let _ = std::fs::remove_dir_all(&dir);
    e
}

/// onnx: a graph output naming a value no node makes (tests/fixtures/onnx/huge.onnx with its
/// output renamed `actioM`): tract's parser indexed its map of values with the name and
/// panicked, `no entry found for key` (tract-onnx `model.rs:192`).
#[test]
fn a_graph_output_no_node_makes_is_an_error() {
    let mut onnx =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/onnx/huge.onnx"))
            .unwrap();
    // The graph's output (field 12, `b`): its ValueInfoProto's name.
    let at = onnx
        .windows(10)
        .position(|w| w == b"b\x18\n\x06action")
        .expect("huge.onnx declares its output `action`");
    onnx[at + 9] = b'M';
    let e = onnx_error("output", &onnx, 5, None);
    assert!(
        e.contains("output.onnx: tract failed loading the model (it panicked: "),
        "{e}"
    );
}

/// onnx: models/hit.onnx with a Transpose's `perm` naming axis 41 of a 2-D tensor: tract's
/// shape inference indexed the axes with it and panicked, `index out of bounds` (tract-hir
/// `permute_axes.rs:21`).
#[test]
fn a_transpose_of_an_axis_that_is_not_there_is_an_error() {
    let mut onnx =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/hit.onnx")).unwrap();
    let at = onnx
        .windows(8)
        .position(|w| w == b"perm@\x01@\x00")
        .expect("hit.onnx transposes with perm [1, 0]");
    onnx[at + 5] = 41;
    let e = onnx_error("hit", &onnx, 12, Some("hit.onnx.data"));
    assert!(
        e.contains("hit.onnx: tract failed loading the model (it panicked: "),
        "{e}"
    );
}

/// The same for a robot description: `robot: {urdf: /dev/zero}` was read until memory ran out.
#[cfg(unix)]
#[test]
fn a_urdf_that_never_ends_is_refused_at_the_size_limit() {
    let e = arbor::robot::load_urdf(Path::new("/dev/zero"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/dev/zero") && e.contains("has more than 16777216 bytes"),
        "{e}"
    );
}

/// And for a policy's model file.
#[cfg(unix)]
#[test]
fn a_model_that_never_ends_is_refused_at_the_size_limit() {
    let e = match arbor::learn::OnnxPolicy::load(Path::new("/dev/zero"), 5, "o", 4, "a") {
        Ok(_) => panic!("/dev/zero is no model"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("has more than 268435456 bytes"), "{e}");
}
