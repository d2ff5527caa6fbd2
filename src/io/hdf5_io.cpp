#include "io/hdf5_io.hpp"

#include <sys/statvfs.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace floe::h5 {

namespace {
/// Rows [offset, offset + n) of a dataset's file space, and a memory space of n rows.
hid_t select_rows(hid_t fspace, int rank, long long offset, long long n, int cols) {
  hsize_t start[2] = {hsize_t(offset), 0}, count[2] = {hsize_t(n), hsize_t(cols)};
  hid_t mspace = H5Screate_simple(rank, count, nullptr);
  if (n > 0) {
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  } else {
    H5Sselect_none(fspace);
    H5Sselect_none(mspace);
  }
  return mspace;
}
}  // namespace

void check(herr_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

std::string space_note(const std::string& path) {
  std::string dir = path.substr(0, path.find_last_of('/') + 1);
  struct statvfs fs {};
  if (statvfs(dir.empty() ? "." : dir.c_str(), &fs) != 0) return "";
  double free = double(fs.f_bavail) * double(fs.f_frsize);
  char text[160];
  if (free < double(1 << 20))
    std::snprintf(text, sizeof text, " (no space left on device: %.0f bytes free in %s)", free,
                  dir.c_str());
  else
    std::snprintf(text, sizeof text, " (%.1f MiB free in %s)", free / (1 << 20), dir.c_str());
  return text;
}

void write_rows(hid_t group, const char* name, hid_t type, const void* data, long long total,
                long long offset, long long n, int cols, hid_t dxpl) {
  hsize_t dims[2] = {hsize_t(total), hsize_t(cols)};
  int rank = cols == 1 ? 1 : 2;
  hid_t fspace = H5Screate_simple(rank, dims, nullptr);
  hid_t dset = H5Dcreate2(group, name, type, fspace, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (dset < 0) throw std::runtime_error(std::string("HDF5: cannot create dataset ") + name);
  if (total == 0) {  // nothing to write (MPI-IO refuses an empty collective write)
    H5Sclose(fspace);
    H5Dclose(dset);
    return;
  }
  hid_t mspace = select_rows(fspace, rank, offset, n, cols);
  check(H5Dwrite(dset, type, mspace, fspace, dxpl, data), name);
  H5Sclose(mspace);
  H5Sclose(fspace);
  H5Dclose(dset);
}

void write_box(hid_t group, const char* name, const float* data, const int global[3],
               const int lo[3], const int count[3], int components, hid_t dxpl) {
  int rank = components == 1 ? 3 : 4;
  hsize_t dims[4] = {hsize_t(global[2]), hsize_t(global[1]), hsize_t(global[0]), hsize_t(components)};
  hsize_t start[4] = {hsize_t(lo[2]), hsize_t(lo[1]), hsize_t(lo[0]), 0};
  hsize_t n[4] = {hsize_t(count[2]), hsize_t(count[1]), hsize_t(count[0]), hsize_t(components)};
  hid_t fspace = H5Screate_simple(rank, dims, nullptr);
  hid_t dset = H5Dcreate2(group, name, H5T_NATIVE_FLOAT, fspace, H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT);
  if (dset < 0) throw std::runtime_error(std::string("HDF5: cannot create dataset ") + name);
  hid_t mspace = H5Screate_simple(rank, n, nullptr);
  if (hsize_t(count[0]) * count[1] * count[2] > 0) {
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, n, nullptr);
  } else {
    H5Sselect_none(fspace);
    H5Sselect_none(mspace);
  }
  check(H5Dwrite(dset, H5T_NATIVE_FLOAT, mspace, fspace, dxpl, data), name);
  H5Sclose(mspace);
  H5Sclose(fspace);
  H5Dclose(dset);
}

void write_array_attribute(hid_t obj, const char* name, hid_t type, const void* values,
                           hsize_t rows, hsize_t cols) {
  hsize_t dims[2] = {rows, cols};
  hid_t sp = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  hid_t at = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(at, type, values), name);
  H5Aclose(at);
  H5Sclose(sp);
}

long long rows(hid_t file, const std::string& name) {
  // Each group on the path first: H5Lexists fails, and prints, where one is missing.
  for (std::size_t at = name.find('/', 1); at != std::string::npos; at = name.find('/', at + 1))
    if (H5Lexists(file, name.substr(0, at).c_str(), H5P_DEFAULT) <= 0) return -1;
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) return -1;
  hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (ds < 0) return -1;
  hid_t sp = H5Dget_space(ds);
  hsize_t dims[3] = {0, 0, 0};
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  H5Sclose(sp);
  H5Dclose(ds);
  return (long long)dims[0];
}

void read_rows(hid_t file, const std::string& name, hid_t type, void* data, long long offset,
               long long n, int cols) {
  long long have = rows(file, name);
  if (have < offset + n)
    throw std::runtime_error("dataset " + name + (have < 0 ? " is missing" : " is too short"));
  hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  hid_t fspace = H5Dget_space(ds);
  int rank = H5Sget_simple_extent_ndims(fspace);
  hid_t mspace = select_rows(fspace, rank, offset, n, cols);
  herr_t e = H5Dread(ds, type, mspace, fspace, H5P_DEFAULT, data);
  H5Sclose(mspace);
  H5Sclose(fspace);
  H5Dclose(ds);
  check(e, "reading " + name);
}

void write_attribute(hid_t obj, const char* name, hid_t type, const void* value) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t at = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(at, type, value), name);
  H5Aclose(at);
  H5Sclose(sp);
}

void write_string(hid_t obj, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  write_attribute(obj, name, type, value.c_str());
  H5Tclose(type);
}

bool read_attribute(hid_t obj, const char* name, hid_t type, void* value) {
  if (H5Aexists(obj, name) <= 0) return false;
  hid_t at = H5Aopen(obj, name, H5P_DEFAULT);
  herr_t e = H5Aread(at, type, value);
  H5Aclose(at);
  return e >= 0;
}

bool read_string(hid_t obj, const char* name, std::string& value) {
  if (H5Aexists(obj, name) <= 0) return false;
  hid_t at = H5Aopen(obj, name, H5P_DEFAULT);
  hid_t ft = H5Aget_type(at);
  size_t n = H5Tget_size(ft);
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, n);
  std::string buf(n, '\0');
  herr_t e = H5Aread(at, type, &buf[0]);
  H5Tclose(type);
  H5Tclose(ft);
  H5Aclose(at);
  value = buf.c_str();
  return e >= 0;
}

namespace {
/// SplitMix64's finaliser: every input bit moves every output bit.
std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Each row on its own (rows add in any order): its words folded by a multiply
/// each, its index and length in, one full mix at the end. `Bytes` fixed (the
/// common row sizes, unrolled) or 0 (any, from row_bytes).
template <size_t Bytes>
std::uint64_t rows_checksum(const unsigned char* b, long long offset, long long n,
                            size_t row_bytes) {
  const size_t size = Bytes ? Bytes : row_bytes, words = size / 8, tail = size % 8;
  std::uint64_t sum = 0;
  for (long long r = 0; r < n; ++r, b += size) {
    std::uint64_t h = (std::uint64_t(offset + r) + 1) * 0x9e3779b97f4a7c15ULL ^ size;
    for (size_t w = 0; w < words; ++w) {
      std::uint64_t x;
      std::memcpy(&x, b + 8 * w, 8);
      h = (h ^ x) * 0xff51afd7ed558ccdULL;
      h ^= h >> 32;
    }
    std::uint64_t x = 0;
    for (size_t t = 0; t < tail; ++t) x |= std::uint64_t(b[8 * words + t]) << (8 * t);
    sum += mix(h ^ x);
  }
  return sum;
}
}  // namespace

std::uint64_t row_checksum(const void* data, long long offset, long long n, size_t row_bytes) {
  const unsigned char* b = static_cast<const unsigned char*>(data);
  switch (row_bytes) {
    case 4: return rows_checksum<4>(b, offset, n, 4);
    case 8: return rows_checksum<8>(b, offset, n, 8);
    case 12: return rows_checksum<12>(b, offset, n, 12);
    default: return rows_checksum<0>(b, offset, n, row_bytes);
  }
}

void Checksums::add(const std::string& name, std::uint64_t partial) {
  names.push_back(name);
  sums.push_back(partial);
}

void Checksums::reduce(MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), int(sums.size()), MPI_UINT64_T, MPI_SUM, comm);
}

void Checksums::write(hid_t file) const {
  for (size_t i = 0; i < names.size(); ++i) {
    hid_t ds = H5Dopen2(file, names[i].c_str(), H5P_DEFAULT);
    if (ds < 0) throw std::runtime_error("HDF5: no dataset " + names[i] + " to sign");
    write_attribute(ds, "checksum", H5T_NATIVE_UINT64, &sums[i]);
    H5Dclose(ds);
  }
}

std::string Checksums::mismatch(hid_t file) const {
  for (size_t i = 0; i < names.size(); ++i) {
    hid_t ds = H5Dopen2(file, names[i].c_str(), H5P_DEFAULT);
    if (ds < 0) return names[i] + " is missing";
    std::uint64_t stored = 0;
    bool has = read_attribute(ds, "checksum", H5T_NATIVE_UINT64, &stored);
    H5Dclose(ds);
    if (has && stored != sums[i]) {
      char text[160];
      std::snprintf(text, sizeof text, "%s does not match its checksum (stored %016llx, read %016llx)",
                    names[i].c_str(), (unsigned long long)stored, (unsigned long long)sums[i]);
      return text;
    }
  }
  return "";
}

hid_t open_parallel(const std::string& path, MPI_Comm comm, bool create) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  hid_t f = create ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl)
                   : H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  return f;
}

}  // namespace floe::h5
