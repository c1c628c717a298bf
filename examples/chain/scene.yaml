# The chain's table: its four objects and two distractors (a red donut, an orange cylinder).
# Positions in metres (table centre = 0, 0), yaw in degrees.
table: {size: [0.6, 0.5]}
objects:
  - {shape: cube, color: red, position: [0.15, -0.12], yaw: 10}
  - {shape: plate, color: blue, position: [-0.10, 0.02]}
  - {shape: cylinder, color: green, position: [0.16, 0.14]}
  - {shape: block, color: yellow, position: [-0.18, -0.16], yaw: 20}
  # distractors
  - {shape: donut, color: red, position: [0.02, 0.17]}
  - {shape: cylinder, color: orange, position: [0.04, -0.17]}
