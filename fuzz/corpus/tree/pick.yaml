# The pick subtask: prime above the object, descend onto it, grasp, ascend holding it: the
# library's `pick` (trees/lib/pick.yaml) at its defaults, seed 001's heights. A tree that
# includes this file calls `pick` and `try_pick` from the library.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/stack.yaml
  goal:                        # the pick subtask: the object held 5 cm up when the tree ends
    condition:
      all:
        - holding: { object: "{source}" }
        - lifted: { object: "{source}", height: 0.05 }
    hold_s: 0
blackboard: { source: cubeA }
include: [lib/pick.yaml]
tree:
  subtree: pick
  object: "{source}"
