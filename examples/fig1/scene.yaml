# The table of the Figure-1 scenario: the plan's objects plus distractors that share a colour
# or a shape with them. Positions in metres (table centre = 0, 0), yaw in degrees.
table: {size: [0.6, 0.5]}
objects:
  - {shape: donut, color: blue, position: [0.12, 0.14]}
  - {shape: plate, color: green, position: [-0.02, -0.05]}
  - {shape: cube, color: red, position: [0.20, -0.12], yaw: 15}
  - {shape: cube, color: orange, position: [-0.20, 0.16], yaw: -10}
  - {shape: banana, color: yellow, position: [0.19, 0.02], yaw: 70}
  - {shape: plate, color: yellow, position: [-0.18, -0.14]}
  # distractors
  - {shape: cube, color: blue, position: [0.03, 0.18], yaw: 30}
  - {shape: donut, color: red, position: [-0.06, 0.10]}
  - {shape: cube, color: green, position: [0.22, 0.17]}
