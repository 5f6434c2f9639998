//! `run::AgentEnv`, the stepping an outside agent drives (what `arbor.make_env` wraps), from
//! Rust: an agent that acts as the slot's model gives the episode `run-tree` runs; the episode
//! ends as the tree and the horizon say; calls out of order are errors; a step sent and received
//! in halves is the whole step.

use std::path::Path;

use arbor::learn::{OnnxPolicy, Reward};
use arbor::run::{AgentEnv, Ending, EnvError};

const PLACE: &str = "trees/place_agent.yaml";

fn open(reward: Reward) -> AgentEnv {
    AgentEnv::open(Path::new(PLACE), &[], reward).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_slots_model_as_the_agent_gives_run_trees_episode() {
    let setup = arbor::run::load_arm(Path::new(PLACE), &[]).unwrap();
    let model = std::sync::Arc::new(
        OnnxPolicy::load(Path::new("models/place.onnx"), 5, "obs", 4, "action").unwrap(),
    );
    let mut policy = model.session().unwrap();
    let mut env = open(Reward::Goal);
    for index in [0, 5] {
        let mut out = env.reset(7, index).unwrap();
        let mut turns = 0;
        while out.end.is_none() {
            let a = policy.run(&out.obs).unwrap().to_vec();
            out = env.step(&a).unwrap();
            turns += 1;
        }
        let end = out.end.unwrap();
        let e = setup
            .episode(index, arbor::run::Keep::default(), 7)
            .unwrap();
        assert_eq!(end.success, e.success, "episode {index}");
        assert_eq!(end.ticks, e.ticks, "episode {index}");
        assert_eq!(end.sim_s.to_bits(), e.sim_s.to_bits(), "episode {index}");
        assert_eq!(end.status, e.status);
        assert!(turns > 0);
        // The sparse reward of the last step is the referee's verdict.
        if end.ending == Ending::Tree {
            assert_eq!(out.reward, f64::from(u8::from(e.success)));
        }
    }
}

#[test]
fn holding_still_is_truncated_at_the_horizon_with_one_turn_a_period() {
    let mut env = open(Reward::Goal);
    env.reset(0, 0).unwrap();
    let mut steps = 0;
    let end = loop {
        let out = env.step(&[0.0, 0.0, 0.0, 1.0]).unwrap();
        steps += 1;
        if let Some(end) = out.end {
            assert!(out.truncated && !out.terminated);
            break end;
        }
    };
    assert_eq!(end.ending, Ending::Horizon);
    // The tree file's horizon is 200 control periods; the agent acts in every one.
    assert_eq!((steps, end.ticks), (200, 200));
}

#[test]
fn calls_out_of_order_and_bad_actions_are_errors() {
    let mut env = open(Reward::Goal);
    assert!(matches!(env.step(&[0.0; 4]), Err(EnvError::Usage(m)) if m.contains("reset")));
    env.reset(0, 0).unwrap();
    assert!(
        matches!(env.step(&[0.0; 3]), Err(EnvError::Usage(m)) if m.contains("[dx, dy, dz, grip]"))
    );
    // A reset in the middle of an episode abandons it cleanly and starts the next.
    let a = env.reset(0, 1).unwrap();
    let b = env.reset(0, 1).unwrap();
    assert_eq!(a.obs, b.obs);
    // A step in halves (what a vector environment does): one action on its way at a time, and
    // the same step as a whole one; a reset with an action on its way still starts clean.
    assert!(matches!(env.receive(), Err(EnvError::Usage(m)) if m.contains("send one first")));
    env.send(&[0.5, 0.0, -0.2, 1.0]).unwrap();
    assert!(
        matches!(env.send(&[0.0; 4]), Err(EnvError::Usage(m)) if m.contains("already on its way"))
    );
    let halves = env.receive().unwrap();
    env.reset(0, 1).unwrap();
    let whole = env.step(&[0.5, 0.0, -0.2, 1.0]).unwrap();
    assert_eq!(halves.obs, whole.obs);
    env.send(&[0.0; 4]).unwrap();
    assert_eq!(env.reset(0, 1).unwrap().obs, a.obs);
    match AgentEnv::open(Path::new("trees/stack.yaml"), &[], Reward::Goal) {
        Err(EnvError::Usage(m)) => assert!(m.contains("no `agent` leaf"), "{m}"),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("a tree without an agent leaf made an environment"),
    }
    match AgentEnv::open(Path::new(PLACE), &[], Reward::Hit) {
        Err(EnvError::Usage(m)) => assert!(m.contains("hit reward"), "{m}"),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("the hit reward fitted an arm scene"),
    }
}

/// The play's learned choice: its model's choice, acted as the agent's discrete action in place
/// of the node's model, gives the episode `run-tree` runs with the model in the node; the serves
/// reward sums to the episode's score, and a play ends after its last serve, not at its first
/// goal.
#[test]
fn a_choose_nodes_model_as_the_agent_gives_run_trees_episode_and_the_serves_reward_its_score() {
    use arbor::task::ServeOutcome;
    let setup = arbor::run::load_hockey(Path::new("trees/hockey_play_choose.yaml"), &[]).unwrap();
    let model = std::sync::Arc::new(
        OnnxPolicy::load(Path::new("models/play_choice.onnx"), 8, "obs", 4, "scores").unwrap(),
    );
    let mut policy = model.session().unwrap();
    let mut env = AgentEnv::open(
        Path::new("trees/hockey_play_choose.yaml"),
        &[],
        Reward::Serves,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(env.spec().choices, Some(4));
    assert_eq!(env.spec().action, ["choice"]);
    for index in [0, 3] {
        let mut out = env.reset(11, index).unwrap();
        let mut score = 0.0;
        while out.end.is_none() {
            let s = policy.run(&out.obs).unwrap();
            // The chooser's rule: the first of the largest scores.
            let k = (0..s.len()).fold(0, |b, k| if s[k] > s[b] { k } else { b });
            out = env.step(&[k as f32]).unwrap();
            score += out.reward;
        }
        let end = out.end.unwrap();
        let e = setup
            .episode(index, arbor::run::Keep::default(), 11)
            .unwrap();
        assert_eq!(end.success, e.success, "episode {index}");
        assert_eq!(end.ticks, e.ticks, "episode {index}");
        assert_eq!(end.sim_s.to_bits(), e.sim_s.to_bits(), "episode {index}");
        let count = |o| e.outcome.serves.iter().filter(|&&s| s == o).count() as f64;
        assert_eq!(
            score,
            count(ServeOutcome::Scored) - count(ServeOutcome::Conceded),
            "episode {index}: the return is the score"
        );
        assert_eq!(e.outcome.serves.len(), 5, "five serves an episode");
    }
    // An action that names no child fails the node; the play's loop asks again next tick.
    env.reset(11, 0).unwrap();
    let out = env.step(&[7.0]).unwrap();
    assert!(out.end.is_none() && out.subtask.is_some());
}
