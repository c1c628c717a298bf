# action names that look like rich console markup
objects: {O1: [blue, donut], O2: [green, plate]}
actions:
  "[/x]": {action: transport, target: O1, reference: {on_top_of: O2}}
  "[red]A2[/red]": {action: transport, target: O2, reference: {left_of: O1}, after: ["[/x]"]}
