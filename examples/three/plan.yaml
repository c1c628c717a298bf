# Three independent actions (any order), each a stacking on its own plate.
objects:
  O1: [red, cube]
  O2: [blue, plate]
  O3: [green, cylinder]
  O4: [yellow, plate]
  O5: [magenta, cube]
  O6: [cyan, plate]
actions:
  A1: {action: transport, target: O1, reference: {on_top_of: O2}}
  A2: {action: transport, target: O3, reference: {on_top_of: O4}}
  A3: {action: transport, target: O5, reference: {on_top_of: O6}}
