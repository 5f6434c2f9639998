# The hit task with one learned leaf, distilled from the scripted `hit` then `ready` of
# trees/hockey_hit.yaml: each control period it reads the puck, the mallet and its last reference
# and commands the next reference (position and velocity) through the same IK, interpolator,
# limiter and PD chain. Trained by python/train_bc.py (see the README's "Learned leaves").
version: 1
task: hockey
rate_hz: 50
world: { task: hit }
tree:
  policy:
    model: ../models/hit.onnx
    observation: puck_position, puck_velocity, mallet_position, mallet_velocity, mallet_reference
