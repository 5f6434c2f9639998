# Seed 001's task with a scripted pick and an agent's place (arbor.make_env): the tree picks
# cubeA with the scripted primitives; then the `agent` leaf acts until cubeA rests on cubeB,
# released. Run by run-tree (no agent attached), the cloned place policy (`model`) acts.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.08 }
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 300
blackboard: { source: cubeA, target: cubeB }
include: [pick.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{source}"
    - reactive_fallback:
        - sequence:
            - on_top: { object: "{source}", on: "{target}" }
            - inverter:
                child:
                  holding: { object: "{source}" }
        - agent:
            observation: ee_to_cubeB, gripper_fingers
            model: ../models/place.onnx
