# A tower of three, built bottom up: cubeA onto cubeB, then cubeC onto cubeA
# (scenes/tower3.yaml). The same pick and place subtrees as trees/stack.yaml, twice.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/tower3.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 1600
blackboard: { base: cubeB, middle: cubeA, top: cubeC }
include: [pick.yaml, place.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{middle}"
    - subtree: place
      object: "{middle}"
      on: "{base}"
    - subtree: pick
      object: "{top}"
    - subtree: place
      object: "{top}"
      on: "{middle}"
