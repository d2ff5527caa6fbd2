# A box 0.4 x 0.3 x 0.2 m turning once a second about z in zero gravity, nothing
# else in the tank: a rigid body engine keeps its angular momentum and kinetic
# energy exactly (validate.py's spin case at 32 cells, one turn; runs/study/spin.yaml).
# beta 0.5: a linear or quadratic mode (--set materials.steel.mode=...) then
# deforms halfway; the rigid mode has no use for it.
domain: {size: [1, 1, 1], cell_size: 0.03125}
gravity: [0, 0, 0]
materials: {steel: {density: 2000, mode: rigid, alpha: 1.0, beta: 0.5, constraint: shape_matching}}
bodies: [{shape: box, material: steel, min: [0.3, 0.35, 0.4], max: [0.7, 0.65, 0.6],
          spin: [0, 0, 6.283185307179586]}]
time: {frames: 20, fps: 20}
