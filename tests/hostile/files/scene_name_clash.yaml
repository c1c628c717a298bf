# the second object is explicitly named like the first one's generated name
objects:
  - {shape: cube, color: red, position: [0.0, 0.0]}
  - {shape: cube, color: blue, position: [0.1, 0.1], name: red_cube}
