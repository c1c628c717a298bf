# Three independent transports on a table of their own (intentio run examples/three/plan.yaml
# --scene examples/three/scene.yaml). Positions in metres (table centre = 0, 0), yaw in degrees.
table: {size: [0.6, 0.5]}
objects:
  - {shape: cube, color: red, position: [0.15, -0.15]}
  - {shape: plate, color: blue, position: [-0.12, 0.12]}
  - {shape: cylinder, color: green, position: [0.18, 0.12]}
  - {shape: plate, color: yellow, position: [-0.15, -0.12]}
  - {shape: cube, color: magenta, position: [-0.02, 0.05], yaw: 20}
  - {shape: plate, color: cyan, position: [0.05, -0.10]}
  - {shape: donut, color: orange, position: [0.05, 0.18]}
