# The stack the other way round: cubeB (5 cm) onto cubeA (4 cm). Only the blackboard differs
# from trees/stack.yaml; the scene's goal reads `source` and `target`, so it scores this stack.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: cubeB, target: cubeA }
include: [pick.yaml, place.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
