# The pick subtask with a leaf trained by reinforcement learning: PPO (python/arbor/training/train_rl.py)
# fine-tuning the cloned pick in trees/pick_agent.yaml's slot at seed 001's ±0.15 m, the wrist's
# turn in its action (seed 001's RL held the wrist fixed). Success: cubeA held 5 cm up.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.15 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 200
  goal:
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
    - policy:
        model: ../models/pick_rl.onnx
        observation: ee_to_cubeA, gripper_fingers, grip_height, face_yaw_cubeA, goal_face_yaw_cubeA
        action: dx, dy, dz, grip, dyaw
