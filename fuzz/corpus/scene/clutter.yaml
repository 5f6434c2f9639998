# The stacking scene with four clutter bricks (4 cm, like cubeA) on the table around the two
# cubes, placed at seed 001's ±0.15 m so that six objects keep 6.4 cm apart.
kind: arm
scene: stack.yaml
placement: { range_m: 0.15 }
clutter:
  count: 4
  shape: { box: [0.02, 0.02, 0.02] }
  mass_kg: 0.064
  colour: [0.6, 0.6, 0.65]
