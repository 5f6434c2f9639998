# Seed 001's pick slot as it trained PPO there: the agent moves the grip point and the gripper
# (dx, dy, dz, grip); the wrist holds its start orientation, "downwards and parallel to the near
# edge of the table" (seed 001 §3.1), whatever the cube's yaw. Placement ±0.15 m. Success: cubeA
# held 5 cm up. trees/pick_agent.yaml is the same slot with the wrist's turn in the action.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.15 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 200                # 10 s: the scripted pick takes about 2.5 s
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
    - agent:
        observation: ee_to_cubeA, gripper_fingers, grip_height
        action: dx, dy, dz, grip
        model: ../models/pick_ppo.onnx   # run by run-tree when no agent is attached
