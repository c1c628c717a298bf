objects:
  - {shape: cube, color: red, position: [0.0, 0.0], name: 'my "cube"'}
