# robosuite's Stack with its Sawyer at the torque level: arbor's own OSC and Sawyer model
# compute the arm's joint torques every 2 ms physics step from the joint state MuJoCo reports
# (robosuite's JOINT_TORQUE controller passes them through, with no gravity compensation of its
# own); robosuite's gripper takes the gripper slot. The tree ticks every 50 ms.
kind: arm
scene: stack.yaml
outside:
  world: robosuite 1.5.2 Stack (Sawyer, arbor's OSC driving its joints)
  command:
    level: torque
    action: [zero, zero, zero, zero, zero, zero, zero, grip]   # JOINT_TORQUE's 7 (replaced), the gripper
