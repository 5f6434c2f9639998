# A cube onto a mat: the stacking scene's cubeA alone on the table, and a region marked on the
# table beside its centre (10 × 10 cm, nothing to collide with) as the place target.
kind: arm
scene: stack.yaml
objects:
  cubeB: ~                          # the stacking scene's second cube is not here
regions:
  mat: { centre: [0.0, 0.22, 0.83], half: [0.05, 0.05, 0.03], mark: true, colour: [0.2, 0.4, 0.9] }
goal:
  # The tree's `source` on the mat (its centre inside the region), released, 0.5 s on.
  condition:
    all:
      - in_region: { object: "{source}", region: "{target}" }
      - not: { holding: { object: "{source}" } }
  hold_s: 0.5
