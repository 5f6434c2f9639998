# A tower of five over the subtree library (trees/lib/): each level is the library's stack_on,
# whose pick and place clear the tower already built (scenes/tower5.yaml).
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/tower5.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 3000
blackboard: { base: cubeB, middle: cubeA, top: cubeC, crown: cubeD, spire: cubeE }
include: [lib/place.yaml]
tree:
  sequence:
    - subtree: stack_on
      object: "{middle}"
      on: "{base}"
    - subtree: stack_on
      object: "{top}"
      on: "{middle}"
    - subtree: stack_on
      object: "{crown}"
      on: "{top}"
    - subtree: stack_on
      object: "{spire}"
      on: "{crown}"
