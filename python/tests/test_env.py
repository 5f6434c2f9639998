"""make_env: a tree with an agent leaf as a Gymnasium environment."""

import math
import pathlib

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import arbor

PLACE = "trees/place_agent.yaml"
STACK = "trees/stack_agent.yaml"
HIT = "trees/hockey_hit_agent.yaml"
DEFEND = "trees/hockey_defend_agent.yaml"


def play(env, policy, seed, episode=None, limit=2000):
    """One episode with `policy` acting; every (obs, reward, terminated, truncated) and the last info."""
    options = None if episode is None else {"episode": episode}
    obs, info = env.reset(seed=seed, options=options)
    steps = [(obs.copy(), 0.0, False, False)]
    for _ in range(limit):
        obs, r, term, trunc, info = env.step(policy(obs))
        steps.append((obs.copy(), r, term, trunc))
        if term or trunc:
            return steps, info
    raise AssertionError("the episode did not end")


def test_check_env_passes_on_the_agent_trees():
    for tree, reward in ((PLACE, "stack"), (STACK, "goal"), (HIT, "hit"), (DEFEND, "goal")):
        check_env(arbor.make_env(tree, reward=reward), skip_render_check=True)


def test_spaces_follow_the_leaf_and_the_controller():
    env = arbor.make_env(PLACE)
    assert env.observation_names == ["ee_to_cubeB.x", "ee_to_cubeB.y", "ee_to_cubeB.z", "gripper_fingers.left", "gripper_fingers.right"]
    assert env.action_names == ["dx", "dy", "dz", "grip"]
    # The OSC saturates each component at ±1.
    assert env.action_space.low.tolist() == [-1.0] * 4 and env.action_space.high.tolist() == [1.0] * 4


def test_the_exported_model_in_the_slot_is_run_trees_episode_bit_for_bit():
    """An agent acting as the leaf's `model` would gives run-tree's episode: same success,
    ticks and simulated time, seed after seed."""
    env = arbor.make_env(PLACE)
    model = arbor.Policy("models/place.onnx", 5, 4)
    for seed in (3, 4):
        steps, info = play(env, model.act, seed)
        cli = arbor.run(PLACE, episodes=1, seed=seed)
        end = info["outcome"]
        assert end["success"] == (cli["successes"] == 1)
        assert end["sim_s"] == pytest.approx(cli["sim_s"], abs=1e-9)
        assert end["ticks"] == cli["control_steps"]


def test_the_defend_agent_acting_as_the_learned_defend_is_its_tree_bit_for_bit():
    """finetune_rl trains the defend in trees/hockey_defend_agent.yaml and evaluates it in
    trees/hockey_defend_learned.yaml: the agent acting as models/defend.onnx must give that
    tree's episode, and the sparse reward must pay its success."""
    env = arbor.make_env(DEFEND, reward="goal")
    model = arbor.Policy("models/defend.onnx", 18, 4)
    seen = set()
    for seed in (11, 12, 13, 14):
        steps, info = play(env, model.act, seed)
        cli = arbor.run("trees/hockey_defend_learned.yaml", episodes=1, seed=seed)
        end = info["outcome"]
        assert end["success"] == (cli["successes"] == 1)
        assert end["sim_s"] == pytest.approx(cli["sim_s"], abs=1e-9)
        assert end["ticks"] == cli["control_steps"]
        assert sum(r for _, r, _, _ in steps) == (1.0 if end["success"] else 0.0)
        seen.add(end["success"])
    # Seed 13 is a miss of the committed model, 11, 12 and 14 are stops: both rewards are checked.
    assert seen == {True, False}


def test_the_same_seed_and_actions_give_the_same_episode():
    env = arbor.make_env(STACK, reward="stack")
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(400, 4)).astype(np.float32)
    runs = []
    for _ in range(2):
        k = iter(actions)
        steps, _ = play(env, lambda o: next(k), seed=7, limit=399)
        runs.append(steps)
    assert len(runs[0]) == len(runs[1])
    for a, b in zip(*runs):
        assert np.array_equal(a[0], b[0]) and a[1:] == b[1:]


def test_a_scripted_pick_runs_before_the_agents_first_turn():
    env = arbor.make_env(STACK, reward="stack")
    obs, info = env.reset(seed=1)
    assert info["subtask"].endswith("/agent")
    # The pick has run: the cube is in the hand, about 15 cm up, so the grip point is well above
    # cubeB (ee_to_cubeB.z < 0) and the fingers are closed on the 2 cm cube.
    assert info["t_s"] > 1.0
    assert obs[2] < -0.05
    assert obs[3] > 0.005 and obs[4] > 0.005


def test_placing_by_hand_ends_with_the_goal_and_the_stack_reward():
    """A hand-written place (move over cubeB, lower, open) terminates with the goal held and
    seed 001's r_stack of 2."""
    env = arbor.make_env(PLACE, reward="stack")

    def place(o):
        dx, dy, dz = o[0], o[1], o[2]
        horizontal = math.hypot(dx, dy)
        if horizontal > 0.004:
            return np.array([dx * 20, dy * 20, 0.0, 1.0], dtype=np.float32)
        if dz < -0.023:  # the held cube's bottom above cubeB's top
            return np.array([dx * 20, dy * 20, max(dz * 10, -0.5), 1.0], dtype=np.float32)
        return np.array([0, 0, 0, -1.0], dtype=np.float32)

    steps, info = play(env, lambda o: np.clip(place(o), -1, 1), seed=2)
    _, reward, terminated, truncated = steps[-1]
    assert terminated and not truncated
    assert info["outcome"]["success"] and info["is_success"]
    assert reward == pytest.approx(2.0)
    # Before the release the reward was r_lift's or r_reach's (cube held), below 2.
    assert all(r < 2.0 for _, r, _, _ in steps[1:-1])


def test_the_sparse_reward_is_the_goal():
    env = arbor.make_env(PLACE, reward="goal")
    model = arbor.Policy("models/place.onnx", 5, 4)
    steps, info = play(env, model.act, seed=3)
    rewards = [r for _, r, _, _ in steps[1:]]
    assert rewards[-1] == float(info["outcome"]["success"])
    assert all(r == 0.0 for r in rewards[:-1])


def test_doing_nothing_is_truncated_at_the_horizon():
    env = arbor.make_env(PLACE, reward="goal")
    steps, info = play(env, lambda o: np.array([0, 0, 0, 1], dtype=np.float32), seed=0)
    _, _, terminated, truncated = steps[-1]
    assert truncated and not terminated
    assert info["outcome"]["ending"] == "horizon"
    assert len(steps) - 1 == 200, "one agent turn a control period, for the 200 of the horizon"


def test_the_hit_reward_penalises_a_violation():
    """An undamped PD (kd = 0, the safety filter off) swung from side to side overshoots the
    joint-velocity bound: seed 002's −9000 lands on that step, and only there."""
    env = arbor.make_env(HIT, reward="hit", world={"safety": {"filter": False}, "pd": {"kd": [0.0, 0.0, 0.0]}})
    obs, info = env.reset(seed=0)
    rewards = []
    for i in range(400):
        side = 0.45 if (i // 10) % 2 else -0.45
        obs, r, term, trunc, info = env.step(np.array([-0.6, side, 0.0, 0.0], dtype=np.float32))
        rewards.append(r)
        if info["violations"] or term or trunc:
            break
    assert info["violations"], "the bound was broken"
    # Without the penalty a step's reward is two mallet-to-puck gaps along x: within ±4 m.
    assert -9004 < rewards[-1] < -8996
    assert all(abs(r) < 4 for r in rewards[:-1])


def test_misuse_is_a_clear_error():
    env = arbor.make_env(PLACE)
    with pytest.raises(ValueError, match="reset"):
        env.step(np.zeros(4, dtype=np.float32))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="4 numbers|action has"):
        env.step(np.zeros(3, dtype=np.float32))
    with pytest.raises(ValueError, match="reward"):
        arbor.make_env(PLACE, reward="fast")
    with pytest.raises(ValueError, match="hit reward"):
        arbor.make_env(PLACE, reward="hit")
    with pytest.raises(ValueError, match="no `agent` leaf"):
        arbor.make_env("trees/stack.yaml")


def test_an_episode_over_before_the_agents_turn_is_passed_over(tmp_path):
    """A scripted part that fails ends the episode before the agent acts: reset moves on."""
    tree = tmp_path / "fail_first.yaml"
    tree.write_text(
        "version: 1\ntask: stack\nrate_hz: 20\n"
        "world: { scene: %s, start: { in_hand: cubeA } }\n"
        "blackboard: { source: cubeA, target: cubeB }\n"
        "tree:\n  sequence:\n    - wait: { seconds: 0.1 }\n    - always_failure: {}\n"
        "    - agent: { observation: ee_to_cubeB }\n" % (str(__import__("pathlib").Path("scenes/stack.yaml").resolve()))
    )
    env = arbor.make_env(tree)
    with pytest.raises(arbor.EpisodeError, match="before the tree ticked an agent"):
        env.reset(seed=0)


def test_an_agent_that_turns_the_wrist_has_a_five_wide_action(tmp_path):
    # The shipped trees keep seed 001's (dx, dy, dz, grip); `action:` adds the wrist's turn.
    assert arbor.make_env(PLACE, reward="goal").action_space.shape == (4,)
    tree = tmp_path / "turn.yaml"
    scene = (pathlib.Path.cwd() / "scenes" / "stack.yaml").as_posix()
    tree.write_text(
        "version: 1\ntask: stack\n"
        f"world: {{ scene: {scene}, start: {{ in_hand: cubeA }}, horizon: 20,"
        " robot: { osc: { kp: 1500, kp_orientation: 1500 } } }\n"
        "blackboard: { source: cubeA, target: cubeB }\n"
        'tree:\n  agent: { observation: "joint_positions", action: "dx, dy, dz, grip, dyaw" }\n'
    )
    env = arbor.make_env(str(tree), reward="goal")
    assert env.action_space.shape == (5,)
    assert np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1)
    obs, _ = env.reset(seed=0)
    start = obs[6]
    for _ in range(6):
        obs, *_ = env.step(np.array([0, 0, 0, 1, 1], dtype=np.float32))
    for _ in range(6):
        obs, *_ = env.step(np.array([0, 0, 0, 1, 0], dtype=np.float32))
    # Six periods at full turn: 6 × 1.5 rad/s × 50 ms = 0.45 rad of the last wrist joint.
    assert abs(abs(obs[6] - start) - 0.45) < 0.05
    with pytest.raises(ValueError, match="dyaw"):
        env.step(np.zeros(4, dtype=np.float32))


def test_a_choose_node_is_a_discrete_choice_and_the_serves_reward_is_the_score():
    env = arbor.make_env("trees/hockey_play_choose.yaml", reward="serves")
    assert isinstance(env.action_space, gym.spaces.Discrete) and env.action_space.n == 4
    check_env(env, skip_render_check=True)
    # Always getting ready (child 3) only waits at home; the scripted choice of
    # trees/hockey_play.yaml through the node strikes and catches, and scores more.
    def scripted(obs):
        x, vx, speed = obs[0], obs[2], math.hypot(obs[2], obs[3])
        return 0 if vx < -0.1 else (1 if x < 0.0 and speed < 0.3 else 3)

    def score(policy):
        total, wins = 0.0, 0
        for k in range(4):
            steps, info = play(env, policy, seed=5, episode=k, limit=20000)
            total += sum(r for _, r, _, _ in steps)
            wins += bool(info["is_success"])
        return total, wins

    assert score(lambda obs: 3)[0] < score(scripted)[0]
    steps, _ = play(env, scripted, seed=5, limit=20000)
    # A play is judged after its last serve: five serves, each +1, -1 or 0.
    assert abs(sum(r for _, r, _, _ in steps)) <= 5
