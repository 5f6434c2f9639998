# The library's place (docs/trees.md#the-subtree-library): `place` puts the held `object` on
# `on`; `stack_on` picks `object` and places it on `on`, retrying a pick that misses and a
# place that stalls or drops. Heights and clearances are ports with defaults; the motions clear
# what stands near their way (trees/lib/pick.yaml says how).
version: 1
task: stack
include: [pick.yaml]
subtrees:
  # Prime the held object `height` above `on`, descend until it is just over `on`'s top face
  # (`offset` higher), release, back up to `lift` above the table or clear of the stack (2 s at
  # most).
  place:
    ports: { height: 0.14, lift: 0.15, clearance: 0.0, offset: 0.0 }
    tree:
      sequence:
        - prime: { above: "{on}", height: "{height}", carrying: "{object}", clearance: "{clearance}" }
        - descend: { onto: "{on}", carrying: "{object}", offset: "{offset}" }
        - ungrasp: {}
        # Released on `on`, the place is done: backing up that stalls against a tall stack
        # (the arm far out over the table's corner) must not fail it into a second pick of the
        # cube just placed.
        - force_success:
            child:
              timeout:
                seconds: 2.0
                child:
                  ascend: { height: "{lift}", clearance: "{clearance}" }
  # Pick `object` (5 tries), then place it on `on` (3 tries, 8 s each); a cube dropped on the
  # way is picked up again and placed once more. Every motion clears the tower by `clearance`;
  # the place primes `place_height` over its target (low, so a tall tower's top is not far to
  # come down).
  stack_on:
    ports: { clearance: 0.03, place_height: 0.06 }
    tree:
      sequence:
        - retry:
            n: 5
            child:
              subtree: try_pick
              object: "{object}"
              clearance: "{clearance}"
        - retry:
            n: 3
            child:
              fallback:
                - timeout:
                    seconds: 8.0
                    child:
                      subtree: place
                      object: "{object}"
                      on: "{on}"
                      clearance: "{clearance}"
                      height: "{place_height}"
                - sequence:
                    - subtree: try_pick
                      object: "{object}"
                      clearance: "{clearance}"
                    - always_failure
