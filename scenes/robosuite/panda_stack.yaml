# robosuite 1.5.2's own Stack (MuJoCo 3.3.7) with its Panda, seen from outside (see stack.yaml
# beside this file). The base scene is arbor's model of the same world with the Panda.
kind: arm
scene: ../panda_stack.yaml
outside:
  world: robosuite 1.5.2 Stack (Panda, OSC_POSE at its default gains)
  quaternion: xyzw
  observation:
    joints: { position: robot0_joint_pos, velocity: robot0_joint_vel }
    # robosuite's PandaGripper: finger 1 open at +0.04 m, closing toward 0; finger 2 the mirror.
    fingers:
      position: robot0_gripper_qpos
      velocity: robot0_gripper_qvel
      open: [0.04, -0.04]
      closing: [-1.0, 1.0]
    tool: { position: robot0_eef_pos, orientation: robot0_eef_quat_site }
    objects:
      cubeA: { position: cubeA_pos, orientation: cubeA_quat }
      cubeB: { position: cubeB_pos, orientation: cubeB_quat }
  # MuJoCo's armature of each arm joint (robosuite's models: 5/(i+1) kg m² for joint i), which
  # the URDF does not carry: arbor's OSC adds it to the mass matrix at the torque level.
  armature: [5.0, 2.5, 1.6667, 1.25, 1.0, 0.8333, 0.7143]
  command:
    level: task_space
    action: [dx, dy, dz, rx, ry, rz, grip]
    max_step_m: 0.05
    max_rotation_rad: 0.5
    grip: { close: 1.0, open: -1.0 }
