# The join's table: its four objects and two distractors (a blue cylinder, a yellow cube).
# Positions in metres (table centre = 0, 0), yaw in degrees.
table: {size: [0.6, 0.5]}
objects:
  - {shape: cube, color: blue, position: [0.14, 0.12], yaw: 25}
  - {shape: cylinder, color: green, position: [0.16, -0.10]}
  - {shape: plate, color: magenta, position: [-0.12, 0.0]}
  - {shape: donut, color: orange, position: [-0.18, 0.17]}
  # distractors
  - {shape: cylinder, color: blue, position: [0.0, -0.18]}
  - {shape: cube, color: yellow, position: [0.03, 0.17], yaw: -15}
