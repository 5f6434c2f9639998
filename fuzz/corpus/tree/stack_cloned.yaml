# Seed 001's learned stacking, like for like: seed 001's ±0.15 m placement and nothing scripted
# in the pick or the place. The pick policy commands the whole of the expert's command — the grip
# point's motion, the gripper and the wrist's turn (`action: dx, dy, dz, grip, dyaw`) — until the
# gripper has been commanded closed for 70 control periods; then the place policy acts until
# cubeA rests on cubeB, released. Both are cloned from trees/stack_demo.yaml at ±0.15 m
# (python/arbor/training/train_bc.py, docs/learned.md).
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.15 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 300                # 15 s: the scripted expert takes about 4 s
blackboard: { source: cubeA, target: cubeB }   # the scene's goal: source on target
tree:
  sequence:
    - reactive_fallback:
        - gripper_closed_for: { ticks: 70 }
        - policy:
            model: ../models/pick_cloned.onnx
            observation: ee_to_cubeA, gripper_fingers, grip_height, face_yaw_cubeA, goal_face_yaw_cubeA
            action: dx, dy, dz, grip, dyaw
    - reactive_fallback:
        - sequence:
            - on_top: { object: cubeA, on: cubeB }
            - inverter:
                child:
                  holding: { object: cubeA }
        - policy:
            model: ../models/place_cloned.onnx
            observation: ee_to_cubeB, gripper_fingers
