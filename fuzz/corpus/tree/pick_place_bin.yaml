# Pick cubeA and put it in the bin beside the table centre (scenes/bin.yaml): the same pick and
# place subtrees as trees/stack.yaml, placing onto the bin's floor.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/bin.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: cubeA, target: bin }
include: [pick.yaml, place.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
