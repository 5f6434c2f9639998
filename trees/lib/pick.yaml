# The library's pick (docs/trees.md#the-subtree-library): include this file, call `pick` or
# `try_pick` with `object:`, and remap only what your task changes. Every height is a port with
# a default, and with `clearance` above 0 the motions clear what already stands on the table:
# `prime` rises first to `clearance` above the tallest object near its way, crosses there and
# comes down over the object; `ascend` clears the tallest object under the hand. The default
# clearance is 0 (straight there: seed 001's pick, which trees/pick.yaml runs); `stack_on`
# passes 3 cm.
version: 1
task: stack
subtrees:
  # Prime `height` above the object, descend onto it (`offset` above its centre), grasp, lift
  # to `lift` above the table.
  pick:
    ports: { height: 0.10, lift: 0.15, clearance: 0.0, offset: 0.0 }
    tree:
      sequence:
        - prime: { above: "{object}", height: "{height}", clearance: "{clearance}" }
        - descend: { onto: "{object}", offset: "{offset}" }
        - grasp: { object: "{object}" }
        - ascend: { height: "{lift}", holding: "{object}", clearance: "{clearance}" }
  # A pick that starts open and clear (`retreat` above the table, or above what is under the
  # hand), then picks; 6 s at most (a pick that stalls fails, for a caller's retry).
  try_pick:
    ports: { retreat: 0.12, height: 0.10, lift: 0.15, clearance: 0.0, offset: 0.0 }
    tree:
      sequence:
        - ungrasp: {}
        - ascend: { height: "{retreat}", clearance: "{clearance}" }
        - timeout:
            seconds: 6.0
            child:
              subtree: pick
              object: "{object}"
              height: "{height}"
              lift: "{lift}"
              clearance: "{clearance}"
              offset: "{offset}"
