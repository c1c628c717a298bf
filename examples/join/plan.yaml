# A join: A3 waits for both A1 and A2, which may run in either order.
objects:
  O1: [blue, cube]
  O2: [green, cylinder]
  O3: [magenta, plate]
  O4: [orange, donut]
actions:
  A1: {action: transport, target: O1, reference: {right_of: O3}}
  A2: {action: transport, target: O2, reference: {behind: O3}}
  A3: {action: transport, target: O4, reference: {on_top_of: O3}, after: [A1, A2]}
