"""validate, load, run and merge, against run-tree's own output."""

import json
import subprocess

import pytest

import arbor


def test_validate_counts_the_nodes_of_a_tree():
    tree = arbor.load("trees/stack.yaml")
    assert arbor.validate("trees/stack.yaml") == len(tree.nodes()) > 10


def test_a_bad_tree_raises_tree_error_naming_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "version: 1\ntask: stack\nrate_hz: 20\ntree:\n  sequence:\n    - prime: { above: cubeA }\n"
        "    - descnd: { onto: cubeA }\n"
    )
    with pytest.raises(arbor.TreeError) as e:
        arbor.validate(bad)
    message = str(e.value)
    assert f"{bad}:7:" in message, message
    assert "descend" in message, "a did-you-mean names the kind meant"
    [err] = e.value.errors
    assert err["line"] == 7 and err["file"] == str(bad)
    with pytest.raises(arbor.TreeError):
        arbor.run(bad)
    with pytest.raises(arbor.TreeError):
        arbor.make_env(bad)


def test_a_bad_world_override_raises_naming_the_field():
    with pytest.raises(arbor.TreeError) as e:
        arbor.run("trees/stack.yaml", world={"placement": {"range_m": "wide"}})
    assert "placement.range_m" in str(e.value)


def test_load_shows_and_lists_nodes():
    t = arbor.load("trees/stack.yaml")
    assert t.task == "stack"
    nodes = t.nodes()
    kinds = [n["kind"] for n in nodes]
    assert kinds.count("prime") == 2 and "grasp" in kinds and "ungrasp" in kinds
    prime = next(n for n in nodes if n["kind"] == "prime")
    assert prime["file"].endswith("trees/lib/pick.yaml") and prime["line"] > 0  # the library's pick
    assert prime["ports"]["above"] == "{object}"
    assert "prime" in t.show() and t.show().count("\n") >= len(nodes)


def test_run_gives_run_trees_report(run_tree, tmp_path):
    out = tmp_path / "r.json"
    subprocess.run(
        [run_tree, "trees/stack.yaml", "--episodes", "4", "--seed", "11", "--json", str(out)],
        check=False,
        capture_output=True,
    )
    cli = json.loads(out.read_text())
    py = arbor.run("trees/stack.yaml", episodes=4, seed=11)
    for k in ("successes", "episodes", "subtasks", "failed_episodes", "sim_s", "sim_ns_total", "control_steps"):
        assert py[k] == cli[k], k
    assert py["successes"] >= 3, "the scripted stack stacks (99.9 % measured)"


def test_world_overrides_from_dicts_and_lists():
    assert arbor.world_overrides({"placement": {"range_m": 0.15}}) == ["placement.range_m=0.15"]
    assert arbor.world_overrides({"placement.range_m": 0.15, "faults": None}) == [
        "placement.range_m=0.15",
        "faults=~",
    ]
    assert arbor.world_overrides(["a=1"]) == ["a=1"]


def test_shards_merge_into_the_whole_run():
    whole = arbor.run("trees/hockey_defend.yaml", episodes=12, seed=5, threads=2)
    parts = [arbor.run("trees/hockey_defend.yaml", episodes=12, seed=5, shard=(k, 3), threads=1) for k in range(3)]
    assert [p["shard"]["first"] for p in parts] == [0, 4, 8]
    merged = arbor.merge(list(reversed(parts)))
    for k in set(whole) | set(merged):
        if k in ("wall_s", "threads"):
            continue
        assert merged.get(k) == whole.get(k), k
    with pytest.raises(ValueError, match="missing"):
        arbor.merge(parts[:2])
