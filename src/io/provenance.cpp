#include "io/provenance.hpp"

#include <hdf5.h>
#include <mpi.h>
#include <openvdb/version.h>
#include <petscsys.h>

#include <sstream>

#include "io/hdf5_io.hpp"
#include "model/scene.hpp"
#include "floe_git_version.hpp"

namespace floe {

std::string provenance() {
  std::ostringstream s;
  s << "floe: " << FLOE_VERSION << "\n";
  s << "commit: " << FLOE_GIT_COMMIT << (FLOE_GIT_DIRTY ? " (with uncommitted changes)" : "")
    << "\n";
#if defined(FLOE_HAVE_CUDA)
  s << "backends: cpu, cuda (architectures " << FLOE_CUDA_ARCHITECTURES << ")\n";
#else
  s << "backends: cpu\n";
#endif
  char mpi[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(mpi, &len);
  std::string m(mpi, len);
  if (size_t cut = m.find_first_of(",\n"); cut != std::string::npos) m.resize(cut);
  int major = 0, minor = 0;
  MPI_Get_version(&major, &minor);
  s << "mpi: " << m << " (MPI " << major << "." << minor << ")\n";
  char petsc[256];
  PetscGetVersion(petsc, sizeof petsc);
  std::string p(petsc);
  while (!p.empty() && p.back() == ' ') p.pop_back();
  s << "petsc: " << p << "\n";
  unsigned hm = 0, hn = 0, hr = 0;
  H5get_libversion(&hm, &hn, &hr);
  s << "hdf5: " << hm << "." << hn << "." << hr << "\n";
  s << "openvdb: " << OPENVDB_LIBRARY_VERSION_STRING << "\n";
  s << "host instruction set: " << (FLOE_HOST_ARCH[0] ? FLOE_HOST_ARCH : "the compiler's default")
    << "\n";
  return s.str();
}

std::string& command_line() {
  static std::string line;
  return line;
}

void write_provenance(hid_t file, const Scene& scene) {
  // Attributes live in the object header (64 KiB in all): a scene longer than
  // any shipped one is cut, and says so.
  const size_t most = 32768;
  std::string text = scene.text.size() <= most ? scene.text
                                               : scene.text.substr(0, most) + "\n... (cut)";
  h5::write_string(file, "provenance", provenance());
  h5::write_string(file, "scene_text", text);
  h5::write_string(file, "command_line", command_line());
}

}  // namespace floe
