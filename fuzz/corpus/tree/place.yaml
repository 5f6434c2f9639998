# The place subtask, starting with cubeA in hand: prime above the target, descend until the
# held cube is just above its top face, release, ascend: the library's `place`
# (trees/lib/place.yaml) at its defaults. A tree that includes this file calls `place` and
# `stack_on` from the library (and, through it, `pick` and `try_pick`).
version: 1
task: stack
rate_hz: 20
world: { scene: ../scenes/stack.yaml, start: { in_hand: cubeA } }
blackboard: { source: cubeA, target: cubeB }
include: [lib/place.yaml]
tree:
  subtree: place
  object: "{source}"
  on: "{target}"
