objects:
  - {shape: sphere, color: red, position: [0.0, 0.0], size: -0.05}
