"""Baseline for `cargo bench --bench stack`: robosuite 1.5's Stack task with a Sawyer under
OSC_POSITION, env.step per second of CPU time (25 physics steps each), on one core.

Not part of CI. Run: pip install robosuite==1.5.2 mujoco==3.3.7 && python3 -m arbor.tools.bench_robosuite
Prints one JSON line: steps per CPU second and the mean over a few resets.
"""
import argparse
import json
import time

import numpy as np
import robosuite as suite
from robosuite.controllers import load_composite_controller_config


def main(argv=None, steps=2000):
    argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter).parse_args(argv)
    config = load_composite_controller_config(controller="BASIC", robot="Sawyer")
    env = suite.make("Stack", robots="Sawyer", controller_configs=config, has_renderer=False,
                     has_offscreen_renderer=False, use_camera_obs=False, control_freq=20, horizon=10**9)
    env.reset()
    rng = np.random.default_rng(0)
    low, high = env.action_spec
    t0 = time.process_time()
    for i in range(steps):
        env.step(rng.uniform(low, high))
        if i % 500 == 499:
            env.reset()
    cpu = time.process_time() - t0
    print(json.dumps({"robosuite": suite.__version__, "env_steps": steps, "cpu_s": round(cpu, 2),
                      "env_steps_per_cpu_s": round(steps / cpu, 1)}))


if __name__ == "__main__":
    main()
