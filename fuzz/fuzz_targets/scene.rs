//! A scene with `--world` overrides, loaded as `run-tree TREE --world K=V` loads it
//! (`run::load_plan`: `arm_scene`/`hockey_scene`, then the robot), then built for episode 0 of
//! seed 0: a scene that passes its checks must also build. The input is the scene file
//! (`scenes/fuzz.yaml` in a scratch copy of the shipped scenes and robots, so `scene:` may name
//! a base scene and `robot.urdf` a shipped robot), then, after a line `--world`, one override
//! per line. A scene with an air-hockey key (`puck_radius`, `table_size`, `mallet_frame`,
//! `serves`) is read by a `task: hockey` tree, any other by a `task: stack` one, both naming
//! it with `world: { scene: ../scenes/fuzz.yaml }`.
#![no_main]

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arbor::bt::Plan;
use arbor::robot::Model;
use arbor::task::{ArmEnv, HockeyEnv, Scene};
use libfuzzer_sys::fuzz_target;

const ARM_TREE: &str = "version: 1\ntask: stack\nworld: { scene: ../scenes/fuzz.yaml }\n\
blackboard: { source: cubeA, target: cubeB }\ntree:\n  always_success: {}\n";
const HOCKEY_TREE: &str = "version: 1\ntask: hockey\nworld: { scene: ../scenes/fuzz.yaml }\n\
tree:\n  always_success: {}\n";

struct State {
    arm: Plan,
    hockey: Plan,
    /// Robots already read, by path: only the shipped ones, which never change.
    models: HashMap<PathBuf, Arc<Model>>,
    robots: PathBuf,
}

thread_local! {
    static STATE: RefCell<Option<State>> = const { RefCell::new(None) };
}

fn plan(name: &str, src: &str, reg_task: &str) -> Plan {
    let file = arbor_fuzz::scratch().join("trees").join(name);
    arbor_fuzz::put(&file, src.as_bytes());
    arbor::run::kind_for(Some(reg_task))
        .expect("a world")
        .plan(&file)
        .expect("the fixed tree loads")
}

/// The robot at `path`, read once if it is a shipped one.
fn model(
    st: &mut State,
    path: &Path,
    load: impl FnOnce() -> Result<Arc<Model>, arbor::task::TaskError>,
) -> Option<Arc<Model>> {
    let shipped = std::fs::canonicalize(path)
        .ok()
        .filter(|p| p.starts_with(&st.robots));
    if let Some(m) = shipped.as_ref().and_then(|p| st.models.get(p)) {
        return Some(m.clone());
    }
    let m = load().ok()?;
    if let Some(p) = shipped {
        st.models.insert(p, m.clone());
    }
    Some(m)
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (scene, overrides) = match text.split_once("\n--world\n") {
        Some((s, o)) => (s, o.lines().map(str::to_owned).collect::<Vec<_>>()),
        None => (text, Vec::new()),
    };
    let dir = arbor_fuzz::scratch();
    arbor_fuzz::put(&dir.join("scenes/fuzz.yaml"), scene.as_bytes());
    STATE.with_borrow_mut(|st| {
        let st = st.get_or_insert_with(|| State {
            arm: plan("fuzz_scene_arm.yaml", ARM_TREE, "stack"),
            hockey: plan("fuzz_scene_hockey.yaml", HOCKEY_TREE, "hockey"),
            models: HashMap::new(),
            robots: std::fs::canonicalize(dir.join("robots")).expect("robots"),
        });
        let seed = arbor::run::episode_seed(0, 0);
        let hockey = ["puck_radius", "table_size", "mallet_frame", "serves"]
            .iter()
            .any(|k| scene.contains(k));
        if hockey {
            let Ok(config) = arbor::run::hockey_scene(&st.hockey, &overrides) else {
                return;
            };
            let path = Path::new("").join(&config.robot);
            let Some(m) = model(st, &path, || config.load_model(Path::new(""))) else {
                return;
            };
            let _ = <HockeyEnv as Scene>::build(&config, m, seed);
        } else {
            let Ok(config) = arbor::run::arm_scene(&st.arm, &overrides) else {
                return;
            };
            let path = config.robot.urdf.clone();
            let Some(m) = model(st, &path, || config.load_model()) else {
                return;
            };
            let _ = <ArmEnv as Scene>::build(&config, m, seed);
        }
    });
});
