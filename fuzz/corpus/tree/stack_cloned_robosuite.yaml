# trees/stack_cloned.yaml adapted in robosuite's own Stack by DAgger: the same two learned
# leaves, nothing scripted in the pick or the place, their networks trained on arbor's
# demonstrations (the first 1,000 of trees/stack_demo.yaml at ±0.15 m) and on 2 rounds of 300
# episodes each driven by the learner in robosuite (its default OSC_POSE gains, ±0.15 m), every
# frame labelled by trees/stack_labeller.yaml ticked in shadow (python -m
# arbor.training.dagger_robosuite, docs/worlds.md#datasets-and-dagger-from-outside).
#   python -m arbor.robosuite trees/stack_cloned_robosuite.yaml --free-base --range 0.15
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
            model: ../models/pick_robosuite.onnx
            observation: ee_to_cubeA, gripper_fingers, grip_height, face_yaw_cubeA, goal_face_yaw_cubeA
            action: dx, dy, dz, grip, dyaw
    - reactive_fallback:
        - sequence:
            - on_top: { object: cubeA, on: cubeB }
            - inverter:
                child:
                  holding: { object: cubeA }
        - policy:
            model: ../models/place_robosuite.onnx
            observation: ee_to_cubeB, gripper_fingers
