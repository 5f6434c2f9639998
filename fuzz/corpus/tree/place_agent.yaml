# The place subtask as an agent's slot (arbor.make_env): cubeA starts in the hand, and the agent
# moves the grip point and the gripper until cubeA rests on cubeB, released. An RL algorithm
# trains the `agent` leaf here; run by run-tree (no agent attached), its `model` acts instead:
# the place policy cloned from the scripted expert (python/arbor/training/train_bc.py).
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  start: { in_hand: cubeA }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 200                # 10 s: the scripted place takes under 2 s
blackboard: { source: cubeA, target: cubeB }
tree:
  reactive_fallback:
    - sequence:
        - on_top: { object: "{source}", on: "{target}" }
        - inverter:
            child:
              holding: { object: "{source}" }
    - agent:
        observation: ee_to_cubeB, gripper_fingers
        model: ../models/place.onnx
