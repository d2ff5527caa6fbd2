# A block pushed through a pool along keyframes: a box mesh (runs/block.obj)
# standing on the floor goes 1 m down the pool in 2 s, turning a quarter turn
# about y on the way, and stops; the water heaps up ahead of it and falls into
# its wake.
domain:
  size: [2.0, 0.5, 0.6]
  cell_size: 0.025           # 80 x 20 x 24 cells

materials:
  water: {density: 1000}

fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [2.0, 0.2, 0.6]}

obstacles:
  - shape: mesh
    file: block.obj
    center: [0.4, 0.2, 0.3]
    size: 0.4
    motion:
      keyframes:
        - {time: 0.0, offset: [0, 0, 0], rotation: [0, 0, 0]}
        - {time: 2.0, offset: [1.0, 0, 0], rotation: [0, 90, 0]}

time:
  frames: 60
  fps: 20                    # 3 s

output:
  directory: out/pushed_block
