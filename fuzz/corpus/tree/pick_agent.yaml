# The pick subtask as an agent's slot (arbor.make_env), for reinforcement learning
# (python/arbor/training/train_rl.py): the agent moves the grip point and the gripper, the wrist's turn too
# (`dyaw`, as trees/stack_cloned.yaml's pick; seed 001's RL held the wrist fixed), until cubeA is held 5 cm up. Placement is
# seed 001's ±0.15 m. trees/pick_rl.yaml runs the trained actor as a `policy` leaf; run by
# run-tree (no agent attached), `model:` acts in the slot.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.15 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 200                # 10 s: the scripted pick takes about 2.5 s
  goal:                       # the pick subtask: cubeA held 5 cm up when the tree ends
    condition:
      all:
        - holding: { object: cubeA }
        - lifted: { object: cubeA, height: 0.05 }
    hold_s: 0
tree:
  reactive_fallback:
    - sequence:
        - holding: { object: cubeA }
        - lifted: { object: cubeA, height: 0.05 }
    - agent:
        observation: ee_to_cubeA, gripper_fingers, grip_height, face_yaw_cubeA, goal_face_yaw_cubeA
        action: dx, dy, dz, grip, dyaw
        model: ../models/pick_rl.onnx   # run by run-tree when no agent is attached
