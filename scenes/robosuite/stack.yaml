# robosuite 1.5.2's own Stack (MuJoCo 3.3.7) with its Sawyer, seen from outside: arbor does not
# simulate this world, robosuite does. The base scene is arbor's model of the same world (the
# robot's URDF, the hand, the cubes' sizes, the table), which the leaves already know; this file
# adds what each of robosuite's observations means and what action its OSC_POSE controller takes.
# Run a tree against it with `python -m arbor.robosuite TREE` (docs/worlds.md).
kind: arm
scene: ../stack.yaml
outside:
  world: robosuite 1.5.2 Stack (Sawyer, OSC_POSE at its default gains)
  quaternion: xyzw                      # robosuite's observations are scalar-last
  observation:
    joints: { position: robot0_joint_pos, velocity: robot0_joint_vel }   # rad, rad/s, j0…j6
    # robosuite's RethinkGripper: its open command holds the left finger at +0.0115 m (the pads
    # 59.6 mm apart, the base scene's open gap) and closing takes it toward −0.0115 m; the right
    # finger is the mirror. It starts each episode wider still, at +0.0208 m.
    fingers:
      position: robot0_gripper_qpos
      velocity: robot0_gripper_qvel
      open: [0.0115, -0.0115]
      closing: [-1.0, 1.0]
    # The grip site's pose, checked every period against the URDF's forward kinematics.
    tool: { position: robot0_eef_pos, orientation: robot0_eef_quat_site }
    objects:
      cubeA: { position: cubeA_pos, orientation: cubeA_quat }
      cubeB: { position: cubeB_pos, orientation: cubeB_quat }
  # MuJoCo's armature of each arm joint (robosuite's models: 5/(i+1) kg m² for joint i), which
  # the URDF does not carry: arbor's OSC adds it to the mass matrix at the torque level.
  armature: [5.0, 2.5, 1.6667, 1.25, 1.0, 0.8333, 0.7143]
  command:
    level: task_space
    # OSC_POSE's delta action (the turn that keeps the tool at the orientation the tree asks
    # for: its start orientation turned about the vertical), then the gripper.
    # robosuite 1.5.2's Sawyer as shipped: its arm base's collision box interpenetrates its first
    # link's, and the contact's friction locks joint j0 (docs/worlds.md); `--free-base` takes the
    # box out of collisions.
    action: [dx, dy, dz, rx, ry, rz, grip]
    max_step_m: 0.05                         # robosuite's output_max for position
    max_rotation_rad: 0.5                    # … and for orientation
    grip: { close: 1.0, open: -1.0 }
