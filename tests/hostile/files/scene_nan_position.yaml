objects:
  - {shape: cube, color: red, position: [.nan, 0.0]}
