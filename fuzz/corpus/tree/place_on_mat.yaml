# Pick cubeA and set it on a mat marked on the table (scenes/mat.yaml): a region as the place
# target, with the library's pick and place; `descend` sets the cube on the region's floor.
version: 1
task: stack
world:
  scene: ../scenes/mat.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: cubeA, target: mat }
include: [lib/pick.yaml, lib/place.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
