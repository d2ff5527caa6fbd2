// Per-material constants, passed to kernels by value.
#pragma once
#include "backend/exec.hpp"

namespace floe {

constexpr int kMaxMaterials = 32;

struct MaterialTable {
  double density[kMaxMaterials];       // kg/m^3
  double mass[kMaxMaterials];          // kg per particle
  double buoyancy[kMaxMaterials];      // upward force on solid particles, fraction of gravity
  double diffusivity[kMaxMaterials];   // b of Eq. 21, m^2/s
  float melting_point[kMaxMaterials];  // +inf for what does not melt
  int melts_into[kMaxMaterials];       // itself for what does not melt
  int air[kMaxMaterials];              // 1 for the air phase (its own velocity field)
  int solid[kMaxMaterials];            // 1 for solids: walls and contact apply, not to liquids
  double reference;                    // density the scaled pressure is taken with
};

}  // namespace floe
