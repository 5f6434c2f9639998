"""python -m arbor.ray_eval on a local Ray cluster (started here, as `ray start --head` starts
one on any node): 2 shards of 200 episodes give the single run's report exactly."""

import json
import os
import secrets
import subprocess
import sys
import tempfile

import pytest

import arbor

TREE = "trees/hockey_hit.yaml"


@pytest.fixture(scope="module")
def cluster():
    ray = os.path.join(os.path.dirname(sys.executable), "ray")
    tmp = tempfile.mkdtemp(prefix="arbor-ray-")
    # Ray 2.61 authenticates every cluster with a token: this cluster's, shared by the driver.
    env = dict(os.environ, RAY_USAGE_STATS_ENABLED="0", RAY_AUTH_MODE="token", RAY_AUTH_TOKEN=secrets.token_hex(16))
    start = subprocess.run(
        [ray, "start", "--head", "--num-cpus", "2", "--port", "0", "--include-dashboard", "false",
         "--temp-dir", tmp, "--disable-usage-stats"],
        capture_output=True, text=True, env=env,
    )
    assert start.returncode == 0, start.stderr + start.stdout
    address = next(
        (line.split("'")[1] for line in start.stdout.splitlines() if "ray.init(address='" in line),
        None,
    ) or "auto"
    yield address, env
    subprocess.run([ray, "stop", "--force"], capture_output=True, env=env)


def test_two_ray_shards_give_the_single_runs_report(cluster, tmp_path):
    address, env = cluster
    out = tmp_path / "all.json"
    r = subprocess.run(
        [sys.executable, "-m", "arbor.ray_eval", TREE, "--episodes", "200", "--seed", "17",
         "--shards", "2", "--json", str(out), "--address", address],
        capture_output=True, text=True, env=env,
    )
    assert r.returncode in (0, 1), r.stderr
    merged = json.loads(out.read_text())
    whole = arbor.run(TREE, episodes=200, seed=17, threads=2)
    assert merged["episodes"] == 200
    for k in set(whole) | set(merged):
        if k in ("wall_s", "threads"):
            continue
        assert merged.get(k) == whole.get(k), k
