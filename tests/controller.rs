//! A tree controlling a world it does not step (`run::Controller`): ticked once per control
//! period by whoever owns the world, it gives the runner's own episode, and an episode closed
//! early halts its running leaf exactly once.

use std::path::Path;

use arbor::bt::Status;
use arbor::run::{ControlError, Controller, Keep, load_arm};
use arbor::skills::arm_registry;
use arbor::task::Scene;

/// The caller steps arbor's own scene between `act`s, as a simulator of its own would: the
/// episode is the runner's, bit for bit (the same ticks, the same final poses, the same verdict).
#[test]
fn the_controllers_loop_is_the_runners_episode() {
    let setup = load_arm(Path::new("trees/stack.yaml"), &[]).unwrap_or_else(|e| panic!("{e}"));
    for i in 0..3 {
        let ran = setup.episode(i, Keep::default(), 7).unwrap();
        let mut world = setup.scene(i, 7).unwrap();
        let mut ctl = Controller::new(setup.plan.clone(), arm_registry()).unwrap();
        ctl.reset(&mut world).unwrap();
        // Each period the world executes the command the tick left, the last one too.
        let status = loop {
            let s = ctl.act(&mut world).unwrap();
            world.step_period();
            if s != Status::Running || world.ended() {
                break s;
            }
        };
        let verdict = world.judge(status == Status::Success, &mut |_| {});
        assert_eq!(verdict.success, ran.success, "episode {i}");
        assert!(verdict.success, "episode {i}: {}", verdict.detail);
        assert_eq!(world.control_ticks(), ran.ticks, "episode {i}");
        assert_eq!(world.final_positions(), ran.final_positions, "episode {i}");
    }
}

/// Closing an episode whose tree still runs halts the running leaf once; closing again, acting
/// after the close and resetting halt nothing more, and `act` before `reset` is an error.
#[test]
fn an_episode_closed_early_halts_its_running_leaf_exactly_once() {
    let setup = load_arm(Path::new("trees/stack.yaml"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut world = setup.scene(0, 7).unwrap();
    let mut ctl = Controller::new(setup.plan.clone(), arm_registry()).unwrap();
    assert!(matches!(ctl.act(&mut world), Err(ControlError::NotStarted)));
    ctl.reset(&mut world).unwrap();
    for _ in 0..10 {
        assert_eq!(ctl.act(&mut world).unwrap(), Status::Running);
        world.step_period();
    }
    let halts = |ctl: &mut Controller<_>| -> Vec<(usize, u32)> {
        let plan = ctl.plan().clone();
        ctl.outcomes()
            .iter()
            .enumerate()
            .filter(|(i, c)| c[2] > 0 && plan.nodes[*i].class == arbor::bt::NodeClass::Action)
            .map(|(i, c)| (i, c[2]))
            .collect()
    };
    assert!(halts(&mut ctl).is_empty(), "nothing halted while running");
    assert_eq!(ctl.close(&mut world), Some(Status::Running));
    let once = halts(&mut ctl);
    assert_eq!(once.len(), 1, "one running leaf: {once:?}");
    assert_eq!(once[0].1, 1, "halted once: {once:?}");
    assert_eq!(ctl.close(&mut world), Some(Status::Running));
    let ticks = ctl.ticks();
    assert_eq!(ctl.act(&mut world).unwrap(), Status::Running);
    assert_eq!(ctl.ticks(), ticks, "a closed episode is not ticked");
    assert_eq!(halts(&mut ctl), once, "closing again halts nothing");
    ctl.reset(&mut world).unwrap();
    assert!(halts(&mut ctl).is_empty(), "a fresh episode, a fresh count");
    assert_eq!(ctl.ticks(), 0);
}
