// Prefix sums on the rank's backend.
#pragma once
#include "floe/array.hpp"
#include "floe/exec.hpp"

namespace floe {

/// \brief In place, a[i] becomes a[0] + ... + a[i-1] (a[0] becomes 0); returns
/// the sum of all of a. CUB's device scan on the GPU, so a grid-sized count
/// array does not travel to the host and back.
Index exclusive_scan(const Exec& ex, Array<int>& a);

}  // namespace floe
