# The reuse table: the plate both placements refer to, the two objects and two distractors.
# Positions in metres (table centre = 0, 0), yaw in degrees.
table: {size: [0.6, 0.5]}
objects:
  - {shape: block, color: red, position: [0.16, 0.10], yaw: 30}
  - {shape: plate, color: cyan, position: [-0.06, 0.0]}
  - {shape: cylinder, color: yellow, position: [0.15, -0.12]}
  # distractors
  - {shape: cylinder, color: red, position: [-0.18, 0.17]}
  - {shape: block, color: yellow, position: [0.05, -0.18], yaw: -20}
