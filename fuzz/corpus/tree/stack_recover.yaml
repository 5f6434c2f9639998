# Stacking that recovers: a pick that fails (the fingers close on nothing, the cube slips, the
# descent stalls against a cube it pushed) is retried from above with the gripper open, up to
# five times; a place that stalls or drops the cube is retried, picking the cube up again first.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: cubeA, target: cubeB }
include: [pick.yaml, place.yaml]
tree:
  sequence:
    - retry:
        n: 5
        child:
          subtree: try_pick
          object: "{source}"
    - retry:
        n: 3
        child:
          fallback:
            - timeout:
                seconds: 8.0
                child:
                  subtree: place
                  object: "{source}"
                  on: "{target}"
            - sequence:                       # dropped on the way: pick it up again, then fail
                - subtree: try_pick           # so the retry places it once more
                  object: "{source}"
                - always_failure
