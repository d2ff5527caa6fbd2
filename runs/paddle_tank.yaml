# A paddle wave tank: a piston paddle (runs/paddle.obj, a mesh obstacle)
# moves 3 cm back and forth once a second at one end of a tank and sends waves
# down it. The validation case `wavemaker` holds a paddle like it against
# linear wavemaker theory.
domain:
  size: [2.0, 0.4, 0.4]
  cell_size: 0.025           # 80 x 16 x 16 cells

materials:
  water: {density: 1000}

fluids:
  - {shape: box, material: water, min: [0.13, 0, 0], max: [2.0, 0.2, 0.4]}   # from the paddle's face

obstacles:
  - shape: mesh
    file: paddle.obj
    center: [0.08, 0.25, 0.2]
    size: 0.6
    motion: {oscillate: {amplitude: [0.03, 0, 0], period: 1.0}}

time:
  frames: 100
  fps: 20                    # 5 s
  max_dt: 0.01

output:
  directory: out/paddle_tank
