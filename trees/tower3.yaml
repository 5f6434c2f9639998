# A tower of three, built bottom up: cubeA onto cubeB, then cubeC onto cubeA
# (scenes/tower3.yaml). Each pick and each place recovers as trees/stack_recover.yaml's do: a
# pick that closes on nothing or stalls is retried from above with the gripper open; a place
# that stalls or drops its cube picks it up again and places it once more.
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
    - subtree: stack_on
      object: "{top}"
      on: "{middle}"
subtrees:
  stack_on:
    sequence:
      - retry:
          n: 5
          child:
            subtree: try_pick
            object: "{object}"
      - retry:
          n: 3
          child:
            fallback:
              - timeout:
                  seconds: 8.0
                  child:
                    subtree: place
                    object: "{object}"
                    on: "{on}"
              - sequence:                       # dropped on the way: pick it up again, then
                  - subtree: try_pick           # fail so the retry places it once more
                    object: "{object}"
                  - always_failure
  try_pick:
    sequence:
      - ungrasp: {}
      - ascend: { height: 0.12 }
      - timeout:
          seconds: 6.0
          child:
            subtree: pick
            object: "{object}"
