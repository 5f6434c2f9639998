# The place subtask with a leaf trained by reinforcement learning: PPO (python/arbor/training/train_rl.py)
# fine-tuning the cloned place in trees/place_agent.yaml's slot at seed 001's ±0.15 m. cubeA starts in the hand; the policy
# moves it and opens the gripper until cubeA rests on cubeB, released (and still does 0.5 s later).
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.15 }
  start: { in_hand: cubeA }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 200
blackboard: { source: cubeA, target: cubeB }   # the scene's goal: source on target
tree:
  reactive_fallback:
    - sequence:
        - on_top: { object: cubeA, on: cubeB }
        - inverter:
            child:
              holding: { object: cubeA }
    - policy:
        model: ../models/place_rl.onnx
        observation: ee_to_cubeB, gripper_fingers
