// How this floe was made: version, commit, backends, CUDA architectures, the
// MPI, PETSc, HDF5 and OpenVDB it runs on, the host instruction set. Printed by
// `floe --version`, at the head of every run's log, and stored with the scene's
// text and the command line as attributes of every frame and checkpoint.
#pragma once
#include <hdf5.h>

#include <string>

namespace floe {

struct Scene;

/// \brief One "key: value" line per fact (MPI may or may not be initialised).
std::string provenance();

/// \brief The command line of this process, set by main (empty in tests).
std::string& command_line();

/// \brief Attributes `provenance`, `scene_text` and `command_line` on an open
/// HDF5 file (a frame or a checkpoint), so the file alone says how it was made.
void write_provenance(hid_t file, const Scene& scene);

}  // namespace floe
