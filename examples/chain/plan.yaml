# A chain of three: each action waits for the one before it.
objects:
  O1: [red, cube]
  O2: [blue, plate]
  O3: [green, cylinder]
  O4: [yellow, block]
actions:
  A1: {action: transport, target: O1, reference: {on_top_of: O2}}
  A2: {action: transport, target: O3, reference: {left_of: O2}, after: [A1]}
  A3: {action: transport, target: O4, reference: {behind: O2}, after: [A2]}
