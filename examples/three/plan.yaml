# Three independent actions (any order): two stackings and one relational placement.
objects:
  O1: [red, cube]
  O2: [blue, plate]
  O3: [green, cylinder]
  O4: [yellow, plate]
  O5: [magenta, cube]
actions:
  A1: {action: transport, target: O1, reference: {on_top_of: O2}}
  A2: {action: transport, target: O3, reference: {on_top_of: O4}}
  A3: {action: transport, target: O5, reference: {behind: O4}}
