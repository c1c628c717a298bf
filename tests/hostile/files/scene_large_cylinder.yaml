# a 20 cm cylinder (radius 6.25 cm) and a cube 7 cm from its axis: they overlap
objects:
  - {shape: cylinder, color: red, position: [0.0, 0.0], size: 0.2}
  - {shape: cube, color: blue, position: [0.05, 0.05]}
