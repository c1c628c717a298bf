# A plan naming an object that is not on the Figure-1 table (no purple sphere): the run must
# end with a diagnosis (the search's failure node), not hang.
objects:
  O1: [purple, sphere]
  O2: [green, plate]
actions:
  A1: {action: transport, target: O1, reference: {on_top_of: O2}}
