// floe's command line: its own arguments apart from PETSc's (single-dash options),
// and what they say. No MPI: the fuzzer (tests/fuzz/fuzz_args.cpp) drives it alone.
#pragma once
#include <string>
#include <vector>

namespace floe {

/// \brief What `floe COMMAND FILE [options]` asks for.
struct Args {
  std::string command, scene, out, backend = "auto", restart, color = "material", size, camera;
  int smooth = -1;  // floe mesh: iterations of mean-curvature flow (-1: its default)
  int fps = 30;     // floe render: the movie's frame rate
  bool surface = false;
  int preview = 0;
  std::vector<std::string> sets;
  bool dry_run = false, quiet = false, check = false, no_frames = false;
  long long steps = 0;
};

/// \brief Splits argv into floe's arguments and PETSc's (single-dash options and
/// their values); petsc starts with argv[0] and ends with a null pointer, as MPI and
/// PETSc read an argument vector.
void split_args(int argc, char** argv, std::vector<char*>& ours, std::vector<char*>& petsc);

/// \brief floe's arguments read; std::invalid_argument names what is wrong.
Args parse_args(const std::vector<char*>& a);

}  // namespace floe
