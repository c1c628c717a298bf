# One object as the reference of two actions (any order): both placed beside the cyan plate.
objects:
  O1: [red, block]
  O2: [cyan, plate]
  O3: [yellow, cylinder]
actions:
  A1: {action: transport, target: O1, reference: {left_of: O2}}
  A2: {action: transport, target: O3, reference: {right_of: O2}}
