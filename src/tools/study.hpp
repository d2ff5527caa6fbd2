// floe study: what accuracy costs. A study file names a scene and the knobs to
// sweep (any scene key, each with its values); every point runs, on its own
// group of ranks when there are several, and is measured for time per step and
// for the errors named, against the analytic answer where there is one and
// else against the finest point of the sweep. Output: study.csv, study.md and,
// when python3 with matplotlib is present, one PNG per metric (error against
// ms/step, the Pareto front marked) from scripts/plot_study.py.
#pragma once
#include <mpi.h>

#include <string>
#include <utility>
#include <vector>

#include "backend/exec.hpp"

namespace floe {

struct StudySpec {
  std::string file;               // the study file, for messages
  std::string scene;              // the scene file, resolved against the study file's folder
  std::vector<std::string> sets;  // --set values for every point
  std::vector<std::pair<std::string, std::vector<std::string>>> knobs;  // key, values
  bool product = false;  // every combination; else one knob at a time from the first values
  std::vector<std::string> metrics;
  int ranks_per_point = 1;
};

/// \brief The metrics floe can measure, in the order they are reported.
const std::vector<std::string>& study_metrics();

/// \brief Parses a study file; errors are SceneErrors naming file, line and key.
StudySpec load_study(const std::string& path);

/// \brief The --set values of every point.
std::vector<std::vector<std::string>> study_points(const StudySpec& spec);

/// \brief Runs every point and writes OUT/study.csv and OUT/study.md (and the
/// plots); collective over comm. Returns the CSV's path.
std::string run_study(const StudySpec& spec, const std::string& out, MPI_Comm comm,
                      const std::string& backend);

}  // namespace floe
