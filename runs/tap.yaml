# A tap pouring into a glass: 0.3 litres a second fall from a spout into a
# glass on the floor of a closed room and fill it (diagnostics.csv:
# emitted_volume beside the filled volume). The glass is a mesh obstacle
# (runs/glass.obj), 0.115 m across inside and 0.2 m tall.
domain:
  size: [0.4, 0.5, 0.4]
  cell_size: 0.00625         # 64 x 80 x 64 cells

materials:
  water: {density: 1000}

sources:
  - shape: cylinder
    material: water
    center: [0.2, 0.42, 0.2]
    radius: 0.015
    height: 0.03
    axis: y
    velocity: [0, -0.5, 0]
    rate: 0.0003             # m^3/s
    end: 4.0

obstacles:                   # the glass (runs/glass.obj), standing on the floor
  - {shape: mesh, file: glass.obj, center: [0.2, 0.1, 0.2], size: 0.2}

time:
  frames: 100
  fps: 20                    # 5 s

output:
  directory: out/tap
