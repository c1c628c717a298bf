# The action plan of the paper's Figure 1, on intentio's Figure-1 scene.
# Two branches that may run in either order: A1 then A2, and A3 then A4.
objects:
  O1: [blue, donut]
  O2: [green, plate]
  O3: [red, cube]
  O4: [orange, cube]
  O5: [yellow, plate]
  O6: [yellow, banana]
actions:
  A1: {action: transport, target: O1, reference: {on_top_of: O2}}
  A2: {action: transport, target: O3, reference: {left_of: O2}, after: [A1]}
  A3: {action: transport, target: O4, reference: {on_top_of: O5}}
  A4: {action: transport, target: O6, reference: {right_of: O2}, after: [A3]}
