# The stack, run by the KUKA iiwa with the Panda's gripper (scenes/iiwa_stack.yaml): trees/stack.yaml's tree unchanged.
version: 1
task: stack
rate_hz: 20
world:
  scene: ../scenes/iiwa_stack.yaml
  robot: { osc: { kp: 1500, kp_orientation: 1500 } }
blackboard: { source: cubeA, target: cubeB }
include: [pick.yaml, place.yaml]
tree:
  sequence:
    - subtree: pick
      object: "{source}"
    - subtree: place
      object: "{source}"
      on: "{target}"
