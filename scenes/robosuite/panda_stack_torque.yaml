# robosuite's Stack with its Panda at the torque level (see stack_torque.yaml).
kind: arm
scene: panda_stack.yaml
outside:
  world: robosuite 1.5.2 Stack (Panda, arbor's OSC driving its joints)
  command:
    level: torque
    action: [zero, zero, zero, zero, zero, zero, zero, grip]
