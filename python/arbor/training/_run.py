"""Running trees and commands from the training modules: one way for all of them.

:func:`run_tree` runs ``run-tree`` (``ARBOR_RUN_TREE``, else ``target/release/run-tree`` of the
checkout, else ``run-tree`` on the PATH) by subprocess in the checkout's root, so the relative
paths the commands name (``trees/…``, ``scenes/…``) resolve as they do for ``run-tree`` there,
and returns its ``--json`` report as a dict. :func:`run_module` runs another module of the
package (``arbor.training.train_bc``) with this Python. Both exit the command (``sys.exit``) with
the child's stderr when it fails; ``run-tree`` exiting 1 (an episode failed) is a result, not an
error (:data:`TREE_OK`).

Scene settings are overridden with ``world=``, as ``--world KEY=VALUE`` strings made by
:func:`arbor.world_overrides`; node ports, by writing a copy of the tree (:mod:`arbor.training._trees`).
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile


def repo_root():
    """The arbor checkout: ``ARBOR_ROOT``, else the first folder holding ``Cargo.toml`` and
    ``trees/`` above this file (a source checkout or an editable install) or above the working
    directory (an installed package run from the checkout)."""
    env = os.environ.get("ARBOR_ROOT")
    if env:
        return os.path.abspath(env)
    for start in (os.path.dirname(os.path.abspath(__file__)), os.getcwd()):
        d = start
        while True:
            if os.path.isfile(os.path.join(d, "Cargo.toml")) and os.path.isdir(os.path.join(d, "trees")):
                return d
            up = os.path.dirname(d)
            if up == d:
                break
            d = up
    return os.getcwd()


ROOT = repo_root()


def _run_tree_binary():
    env = os.environ.get("ARBOR_RUN_TREE")
    if env:
        return env
    built = os.path.join(ROOT, "target", "release", "run-tree")
    if os.path.exists(built):
        return built
    return shutil.which("run-tree") or built


RUN_TREE = _run_tree_binary()
# run-tree exits 1 when an episode failed: a result, not an error.
TREE_OK = (0, 1)


def run(cmd, ok=(0,), echo=True, env=None):
    """Runs `cmd` in the checkout's root, its output captured; exits naming it and showing the
    end of its stderr if its exit code is not in `ok`. With `echo`, prints it (``+ …``) first."""
    cmd = [str(c) for c in cmd]
    if echo:
        print("+ " + " ".join(cmd), file=sys.stderr, flush=True)
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    if r.returncode not in ok:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-4000:]}")
    return r


def run_tree(tree, *args, episodes=None, seed=None, world=None, report=None, ok=TREE_OK, echo=True):
    """Runs ``run-tree TREE [--episodes N] [--seed S] [--world K=V]… ARGS… --json REPORT`` and
    returns the report as a dict. `world` is a dict or ``KEY=VALUE`` list
    (:func:`arbor.world_overrides`); `report` is where the JSON is kept (default: a temporary
    file, removed); `args` are further flags (``--record DIR``, ``--expert TREE``, …)."""
    cmd = [RUN_TREE, tree]
    if episodes is not None:
        cmd += ["--episodes", str(episodes)]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    if world:
        from arbor import world_overrides

        for w in world_overrides(world):
            cmd += ["--world", w]
    cmd += [str(a) for a in args]
    if report is not None:
        run(cmd + ["--json", report], ok, echo)
        with open(os.path.join(ROOT, report)) as f:
            return json.load(f)
    with tempfile.TemporaryDirectory() as scratch:
        out = os.path.join(scratch, "report.json")
        run(cmd + ["--json", out], ok, echo)
        with open(out) as f:
            return json.load(f)


def run_module(module, *args, ok=(0,), echo=True):
    """Runs ``python -m MODULE ARGS…`` with this Python, the `arbor` package this process
    imported first on its path (the child runs in the checkout's root)."""
    import arbor

    env = dict(os.environ)
    here = os.path.dirname(os.path.dirname(os.path.abspath(arbor.__file__)))
    env["PYTHONPATH"] = os.pathsep.join([here] + [p for p in [env.get("PYTHONPATH")] if p])
    return run([sys.executable, "-m", module, *args], ok, echo, env=env)
