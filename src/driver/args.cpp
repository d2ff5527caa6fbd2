#include "driver/args.hpp"

#include <stdexcept>

namespace floe {

namespace {
/// A whole number from the command line, or an error naming the option.
long long whole_number(const std::string& option, const std::string& text, long long lo,
                       long long hi) {
  size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument(option + " takes a whole number, not '" + text + "'");
  if (v < lo || v > hi)
    throw std::invalid_argument(option + " takes " + std::to_string(lo) + " to " +
                                std::to_string(hi) + ", not " + text);
  return v;
}

}  // namespace

void split_args(int argc, char** argv, std::vector<char*>& ours, std::vector<char*>& petsc) {
  petsc.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    bool single = argv[i][0] == '-' && argv[i][1] != '-' && argv[i][1] != '\0';
    if (!single) {
      ours.push_back(argv[i]);
      continue;
    }
    petsc.push_back(argv[i]);
    if (i + 1 < argc && argv[i + 1][0] != '-') petsc.push_back(argv[++i]);
  }
  // MPI and PETSc read argv as C does: argv[argc] is a null pointer.
  petsc.push_back(nullptr);
}

Args parse_args(const std::vector<char*>& a) {
  Args r;
  auto need = [&](size_t& i) -> std::string {
    if (i + 1 >= a.size()) throw std::invalid_argument(std::string(a[i]) + " needs a value");
    return a[++i];
  };
  for (size_t i = 0; i < a.size(); ++i) {
    std::string s = a[i];
    if (s == "--out")
      r.out = need(i);
    else if (s == "--set")
      r.sets.push_back(need(i));
    else if (s == "--backend")
      r.backend = need(i);
    else if (s == "--dry-run")
      r.dry_run = true;
    else if (s == "--quiet")
      r.quiet = true;
    else if (s == "--no-frames")
      r.no_frames = true;
    else if (s == "--check")
      r.check = true;
    else if (s == "--restart")
      r.restart = need(i);
    else if (s == "--color")
      r.color = need(i);
    else if (s == "--surface")
      r.surface = true;
    else if (s == "--preview")
      r.preview = int(whole_number(s, need(i), 0, 1000000));
    else if (s == "--size")
      r.size = need(i);
    else if (s == "--smooth")
      r.smooth = int(whole_number(s, need(i), 0, 1000));
    else if (s == "--fps")
      r.fps = int(whole_number(s, need(i), 1, 240));
    else if (s == "--camera")
      r.camera = need(i);
    else if (s == "--steps")
      r.steps = whole_number(s, need(i), 1, 1000000000000LL);
    else if (s.rfind("--", 0) == 0)
      throw std::invalid_argument("unknown option " + s);
    else if (r.command.empty())
      r.command = s;
    else if (r.scene.empty())
      r.scene = s;
    else
      throw std::invalid_argument("unexpected argument " + s);
  }
  if (r.command != "run" && r.command != "study" && r.command != "mesh" && r.command != "render")
    throw std::invalid_argument("unknown command '" + r.command + "' (run, study, mesh, render)");
  if (r.scene.empty()) throw std::invalid_argument("floe " + r.command + " needs a file");
  return r;
}


}  // namespace floe
