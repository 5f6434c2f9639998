# Four cubes for a tower: the tower-of-three scene with a yellow cubeD. Built bottom up: cubeA
# onto cubeB, cubeC onto cubeA, cubeD onto cubeC (trees/tower4.yaml).
kind: arm
scene: tower3.yaml
objects:
  cubeD:
    shape: { box: [0.02, 0.02, 0.02] }
    mass_kg: 0.064
    colour: [0.9, 0.8, 0.15]
# Four cubes in ±0.12 m, each at least 10 cm from the others: the hand (its palm is wider than
# its open fingers) going down onto a cube 6-9 cm from the tower knocked it in 14 of 200 at
# tower3's ±0.1 m and 6.4 cm (docs/stacking.md).
placement: { range_m: 0.12, min_separation_m: 0.10 }
goal:
  condition:
    all:
      - on_top: { object: "{middle}", on: "{base}" }
      - on_top: { object: "{top}", on: "{middle}" }
      - on_top: { object: "{crown}", on: "{top}" }
      - not: { holding: { object: "{crown}" } }
  hold_s: 0.5
