# A test tree: cubeA in the hand, an agent that observes the positions the stack reward is
# computed from (python/tests/test_rewards.py).
version: 1
task: stack
rate_hz: 20
world:
  scene: ../../scenes/stack.yaml
  start: { in_hand: cubeA }
  horizon: 120
blackboard: { source: cubeA, target: cubeB }
tree:
  agent:
    observation: cubeA_position, cubeB_position, grip_position
