# Seed 001's scripted expert as a tree: pick cubeA, place it on cubeB.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  placement: { range_m: 0.08 }   # the reference placement; seed 001 used 0.15
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }   # seed 001 variant stiffness
blackboard: { source: cubeA, target: cubeB }
include: [pick.yaml, place.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
