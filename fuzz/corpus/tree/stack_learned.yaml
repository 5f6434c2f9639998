# Seed 001's learned stacking: the pick policy acts until the gripper has been commanded closed
# for 70 control periods, then the place policy acts until cubeA rests on cubeB, released.
# Both are 5-32-4 networks cloned from trees/stack.yaml (python/arbor/training/train_bc.py); the wrist yaw is
# the control layer's, kept square to cubeA while picking (`align`), as the scripted leaves do.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.08 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 300                # 15 s: the scripted expert takes 3.7 s
blackboard: { source: cubeA, target: cubeB }   # the scene's goal: source on target
tree:
  sequence:
    - reactive_fallback:
        - gripper_closed_for: { ticks: 70 }
        - policy:
            model: ../models/pick.onnx
            observation: ee_to_cubeA, gripper_fingers, grip_height
            align: cubeA
    - reactive_fallback:
        - sequence:
            - on_top: { object: cubeA, on: cubeB }
            - inverter:
                child:
                  holding: { object: cubeA }
        - policy:
            model: ../models/place.onnx
            observation: ee_to_cubeB, gripper_fingers
