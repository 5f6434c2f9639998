# The place subtask, starting with cubeA in hand: prime above the target, descend until the
# held cube is just above its top face, release, ascend.
version: 1
task: stack
rate_hz: 20
world: { scene: ../scenes/stack.yaml, start: { in_hand: cubeA } }
blackboard: { source: cubeA, target: cubeB }
tree:
  subtree: place
  object: "{source}"
  on: "{target}"
subtrees:
  place:
    sequence:
      - prime: { above: "{on}", height: 0.14, carrying: "{object}" }
      - descend: { onto: "{on}", carrying: "{object}" }
      - ungrasp: {}
      - ascend: { height: 0.15 }
