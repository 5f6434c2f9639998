# The pick subtask: prime above the object, descend onto it, grasp, ascend holding it.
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
tree:
  subtree: pick
  object: "{source}"
subtrees:
  pick:
    sequence:
      - prime: { above: "{object}", height: 0.10 }
      - descend: { onto: "{object}" }
      - grasp: { object: "{object}" }
      - ascend: { height: 0.15, holding: "{object}" }
