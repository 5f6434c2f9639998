"""Training and evaluation commands of learned leaves: behaviour cloning, DAgger, RL.

Each module is a command (``python -m arbor.training.train_bc --help``, or its console script,
``arbor-train-bc``) with a ``main(argv=None)``. Nothing heavy is imported here or by ``import
arbor``: PyTorch, Stable-Baselines3, onnx, pyarrow and matplotlib are imported by the modules
that need them, when they run.

- :mod:`~arbor.training.train_bc`: behaviour cloning of one subtask from a recording, to ONNX.
- :mod:`~arbor.training.train_rl`: PPO, SAC or TD3 of a tree's ``agent`` leaf (Stable-Baselines3).
- :mod:`~arbor.training.finetune_rl`: PPO fine-tuning of a cloned residual policy in its tree.
- :mod:`~arbor.training.dagger`: DAgger for the learned stacking trees.
- :mod:`~arbor.training.dagger_robosuite`: DAgger for the cloned stack in robosuite's own Stack.
- :mod:`~arbor.training.dagger_defend`: the learned air-hockey defend, cloning then DAgger.
- :mod:`~arbor.training.data_efficiency`: cloning and DAgger against the labelled episodes.
- :mod:`~arbor.training.defend_catches`: how a defend meets the puck, from recordings.
- :mod:`~arbor.training.mean_onnx`: the mean of several policies as one ONNX model.
- :mod:`~arbor.training.strip_onnx`: strips the exporter's provenance from ONNX files.
- :mod:`~arbor.training.plot_rl`: learning curves of train_rl and finetune_rl runs.
- :mod:`~arbor.training.check_dataset`: opens a recording as LeRobot v3.0 does (pyarrow, numpy).

The commands that run trees share :mod:`arbor.training._run` (``run-tree`` by subprocess, its
``--json`` report parsed) and :mod:`arbor.training._trees` (a tree copied with its paths made
absolute and node ports set on the parsed YAML).
"""
