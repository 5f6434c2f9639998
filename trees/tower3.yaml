# A tower of three, built bottom up over the subtree library (trees/lib/): cubeA onto cubeB,
# then cubeC onto cubeA (scenes/tower3.yaml). Each level is the library's stack_on: a pick that
# closes on nothing or stalls is retried from above with the gripper open; a place that stalls
# or drops its cube picks it up again and places it once more; every motion clears the tower.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/tower3.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
  horizon: 1600
blackboard: { base: cubeB, middle: cubeA, top: cubeC }
include: [lib/place.yaml]
tree:
  sequence:
    - subtree: stack_on
      object: "{middle}"
      on: "{base}"
    - subtree: stack_on
      object: "{top}"
      on: "{middle}"
