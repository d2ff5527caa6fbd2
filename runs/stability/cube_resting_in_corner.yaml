# A steel cube seeded flush in a corner of an empty tank, resting there under
# gravity. The pressure solve sees it as a liquid column spreading from the
# corner: the side walls' pushes slid it off them and the spreading turned it
# and lifted it by its corners (0.25 h in 2 s, with a kinetic energy that
# never settled). The walls now hold it (hold_against_walls); the invariants
# check that it stays rigid, and Contact.ABodyPlacedAgainstTheWalls... that
# it stays within 1 % of h.
domain: {size: [1, 0.5, 0.5], cell_size: 0.03125}   # 32 x 16 x 16 cells
materials:
  steel: {density: 2000, mode: rigid, alpha: 1.0, bounce: 0.5}
bodies:
  - {shape: box, material: steel, min: [0, 0, 0], max: [0.3125, 0.3125, 0.3125]}
time: {frames: 20, fps: 10, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/cube_resting_in_corner}
