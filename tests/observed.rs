//! The two views of an arm world agree where they should: what the robot's gripper and camera
//! tell a leaf (`ArmView`) against what the referee judges by (`ArmTruth`, Rapier's contacts).
//! Every shipped scripted tree is ticked by hand so each control period can be compared.

use std::path::Path;

use arbor::bt::Status;
use arbor::run::load_arm;
use arbor::task::{ArmEnv, ArmView, Scene};

/// Runs `episodes` of `tree` and counts, over every control period and every object, the
/// periods the gripper's `holding` agrees and disagrees with both pads touching the object,
/// and the periods the pads touch it at all.
fn holding_agreement(tree: &str, world: &[&str], episodes: u64) -> (u64, u64, u64) {
    let s = load_arm(Path::new(tree), world).unwrap_or_else(|e| panic!("{e}"));
    let (mut agree, mut disagree, mut held) = (0, 0, 0);
    for seed in 0..episodes {
        let mut env = ArmEnv::build(&s.config, s.model.clone(), 1000 + seed).expect("scene builds");
        let mut tree = s.plan.build(&s.registry).expect("tree builds");
        let names = env.object_names();
        while !env.ended() && env.fault().is_none() {
            let status = tree.tick(&mut env);
            env.step_period();
            for n in &names {
                let (seen, truth) = (env.holding(n), env.truth().holding(n));
                held += u64::from(truth);
                if seen == truth {
                    agree += 1;
                } else {
                    disagree += 1;
                }
            }
            if status != Status::Running {
                break;
            }
        }
    }
    (agree, disagree, held)
}

/// The scripted stack, its tower of three and the Panda's stack: the gripper says it holds a
/// cube exactly when both pads touch it, every period of 10 episodes each.
#[test]
fn the_gripper_holds_exactly_what_both_pads_touch() {
    for (tree, world) in [
        ("trees/stack.yaml", &[][..]),
        ("trees/tower3.yaml", &[][..]),
        ("trees/stack_panda.yaml", &[][..]),
    ] {
        let (agree, disagree, held) = holding_agreement(tree, world, 10);
        assert!(
            held > 100,
            "{tree}: the pads touched a cube in only {held} periods"
        );
        assert_eq!(
            disagree, 0,
            "{tree}: {disagree} periods disagree, {agree} agree"
        );
    }
}

/// Under a camera with 5 mm of noise the gripper still holds what the pads touch: noise on the
/// object's position never makes a held cube seem to drop (a carried cube would be chased),
/// and almost never makes the cube below seem held.
#[test]
fn camera_noise_does_not_drop_a_held_cube() {
    let (agree, disagree, held) =
        holding_agreement("trees/stack.yaml", &["faults.obs_noise_m=0.005"], 10);
    assert!(held > 100, "the pads touched a cube in only {held} periods");
    assert!(
        disagree * 200 <= held,
        "{disagree} periods disagree ({agree} agree, {held} held): more than one in 200"
    );
}
