# Seed 001's stacking with both leaves trained by reinforcement learning (python/arbor/training/train_rl.py,
# PPO fine-tuning the cloned policies in their slots): the pick policy of trees/pick_rl.yaml acts
# until cubeA is held 12 cm up, then the place policy of trees/place_rl.yaml acts until cubeA
# rests on cubeB, released. Seed 001's ±0.15 m placement; nothing scripted (the pick turns the
# wrist itself: `action: dx, dy, dz, grip, dyaw`).
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.15 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 400                # 20 s: both slots' horizons
blackboard: { source: cubeA, target: cubeB }   # the scene's goal: source on target
tree:
  sequence:
    - reactive_fallback:
        # Handed over where the place's cloned start was (the expert lifts to 15 cm): at 5 cm,
        # the place starts from states it never saw and stacks 65 %.
        - sequence:
            - holding: { object: cubeA }
            - lifted: { object: cubeA, height: 0.12 }
        - policy:
            model: ../models/pick_rl.onnx
            observation: ee_to_cubeA, gripper_fingers, grip_height, face_yaw_cubeA, goal_face_yaw_cubeA
            action: dx, dy, dz, grip, dyaw
    - reactive_fallback:
        - sequence:
            - on_top: { object: cubeA, on: cubeB }
            - inverter:
                child:
                  holding: { object: cubeA }
        - policy:
            model: ../models/place_rl.onnx
            observation: ee_to_cubeB, gripper_fingers
