# a scene with a typo on line 7
domain: {size: [1, 1, 1], cell_size: 0.125}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.5, 1]}]
time:
  frames: 2
  fsp: 30
