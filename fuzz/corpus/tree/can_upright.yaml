# Pick a standing can and set it upright on a coaster (scenes/can.yaml): the library's pick and
# place at their defaults, as trees/stack.yaml runs them.
version: 1
task: stack
world:
  scene: ../scenes/can.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: can, target: coaster }
include: [lib/place.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
