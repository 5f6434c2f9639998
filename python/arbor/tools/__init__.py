"""Maintainer tools: fixtures, robot models and baselines (not part of CI).

- :mod:`~arbor.tools.mjcf_to_urdf`: a URDF for arbor from a robosuite robot and gripper (numpy).
- :mod:`~arbor.tools.make_onnx_fixtures`: the ONNX test fixtures (torch, onnx, onnxruntime).
- :mod:`~arbor.tools.make_dynamics_fixture`: golden kinematics and dynamics (Pinocchio).
- :mod:`~arbor.tools.compare_mujoco`: a converted URDF against robosuite's model in MuJoCo (Pinocchio).
- :mod:`~arbor.tools.bench_pytrees`: the py_trees baseline of ``cargo bench --bench tick``.
- :mod:`~arbor.tools.bench_robosuite`: the robosuite baseline of ``cargo bench --bench stack``.

Each is ``python -m arbor.tools.<name>`` or its console script (``arbor-mjcf-to-urdf``, …).
"""
