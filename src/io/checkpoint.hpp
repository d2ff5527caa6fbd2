// Checkpoints: the whole state of a run in one collective HDF5 file (written
// under a temporary name and renamed), from which `floe run --restart`
// continues. Particles keep each rank's slice in order, so a restart on the
// same rank count reproduces the run; on another count every rank takes the
// particles in its box. The pressure (the solver's initial guess) is stored as
// one global field, so it too is independent of the decomposition.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "state/simulation.hpp"

namespace floe {

/// \brief A checkpoint that cannot be used: missing, truncated, damaged (a
/// dataset that does not match its checksum), foreign, or from another scene. The message names the
/// file and what is wrong.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief OUT/checkpoints/ckpt_<step>.h5.
std::string checkpoint_path(const std::string& out, std::int64_t step);

/// \brief The newest complete checkpoint under OUT/checkpoints, or "".
std::string latest_checkpoint(const std::string& out);

/// \brief Writes the state (collective) and keeps the newest `keep` files.
/// Resets the solvers' reused multigrid hierarchies, as a restart does, so the
/// run that goes on and the one restarted from here take the same steps.
void write_checkpoint(Simulation& sim, const std::string& out, int keep = 2);

/// \brief The checkpoints under OUT/checkpoints, newest first.
std::vector<std::string> checkpoints_newest_first(const std::string& out);

/// \brief Loads the newest checkpoint under OUT/checkpoints that reads whole
/// (collective): one refused (damaged, truncated) gives way to the one before it,
/// each refusal added to `refused` with its reason. Returns the file taken;
/// throws CheckpointError naming every refusal when none can be read.
std::string read_newest_checkpoint(Simulation& sim, const std::string& out,
                                   std::vector<std::string>& refused);

/// \brief Loads a checkpoint into sim, made by make_simulation from the same
/// scene (collective). Throws CheckpointError on any mismatch.
void read_checkpoint(Simulation& sim, const std::string& path);

}  // namespace floe
