# A tower of three, built bottom up: cubeA onto cubeB, then cubeC onto cubeA
# (scenes/tower3.yaml), each level the library's stack_on (trees/lib/place.yaml) with seed
# 001's straight motions: a pick that closes on nothing or stalls is retried from above with
# the gripper open; a place that stalls or drops its cube picks it up again and places it once
# more.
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
    - subtree: stack_on
      object: "{middle}"
      on: "{base}"
      clearance: 0.0
      place_height: 0.14
    - subtree: stack_on
      object: "{top}"
      on: "{middle}"
      clearance: 0.0
      place_height: 0.14
