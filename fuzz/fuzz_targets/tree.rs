//! The tree loader as `run-tree` and `validate` use it (`run::plan_tree`): the fuzzed file is
//! `trees/fuzz.yaml` in a scratch copy of the shipped trees, so its `include:` of `pick.yaml`,
//! its subtrees and its `task:` resolve; the plan is then built against the world's registry,
//! which checks every leaf and loads any ONNX model a `policy` leaf names.
#![no_main]

use std::cell::RefCell;

use arbor::bt::{Loader, ManualClock, Registry};
use arbor::task::{ArmEnv, HockeyEnv};
use libfuzzer_sys::fuzz_target;

struct Regs {
    clock: Registry<ManualClock>,
    arm: Registry<ArmEnv>,
    hockey: Registry<HockeyEnv>,
}

thread_local! {
    // Built once: a registry also caches the models its policy leaves loaded, as in a run.
    static REGS: RefCell<Option<Regs>> = const { RefCell::new(None) };
}

fuzz_target!(|data: &[u8]| {
    let file = arbor_fuzz::scratch().join("trees/fuzz.yaml");
    arbor_fuzz::put(&file, data);
    REGS.with_borrow_mut(|regs| {
        let r = regs.get_or_insert_with(|| Regs {
            clock: Registry::new(),
            arm: arbor::skills::arm_registry(),
            hockey: arbor::skills::hockey_registry(),
        });
        // As `run::plan_tree`: the `task:` picks the registry that checks the rest.
        match arbor::run::task_of(&file).as_deref() {
            None | Some("none") => {
                let _ = Loader::new(&r.clock)
                    .plan(&file)
                    .and_then(|p| p.build(&r.clock));
            }
            Some("stack" | "arm") => {
                let _ = Loader::new(&r.arm)
                    .plan(&file)
                    .and_then(|p| p.build(&r.arm));
            }
            Some("hockey") => {
                let _ = Loader::new(&r.hockey)
                    .plan(&file)
                    .and_then(|p| p.build(&r.hockey));
            }
            Some(t) => assert!(arbor::run::kind_for(Some(t)).is_err()),
        }
    });
});
