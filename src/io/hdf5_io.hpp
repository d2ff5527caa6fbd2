// Small helpers over the HDF5 C API shared by frames and checkpoints: row
// blocks of a global dataset written and read collectively, and attributes.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>

#include <string>
#include <vector>

namespace floe::h5 {

/// \brief Throws with `what` when an HDF5 call failed.
void check(herr_t e, const std::string& what);

/// \brief What a failed write's message adds: the free space of the file
/// system that holds `path`, "no space left on device" when under 1 MiB.
std::string space_note(const std::string& path);

/// \brief Runs write(), every HDF5 call that makes the file `tmp` (a frame or a
/// checkpoint under its temporary name); when one fails, throws again naming the
/// kind, the file and the space left, and that the earlier ones are whole (they
/// were renamed into place before this one began).
template <class F>
void writing(const char* kind, const std::string& tmp, F&& write) {
  try {
    write();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("writing ") + kind + " " + tmp + ": " + e.what() +
                             space_note(tmp) + "; the " + kind + "s before it are whole");
  }
}

/// \brief Writes this rank's rows [offset, offset + n) of a global (total x cols)
/// dataset `name` under `group` (collective through dxpl).
void write_rows(hid_t group, const char* name, hid_t type, const void* data, long long total,
                long long offset, long long n, int cols, hid_t dxpl);

/// \brief Rows [offset, offset + n) of dataset `name` (cols values each) into data.
/// Throws when the dataset is missing or shorter.
void read_rows(hid_t file, const std::string& name, hid_t type, void* data, long long offset,
               long long n, int cols);

/// \brief Writes this rank's box of a global 3-D field `name` (nz x ny x nx x
/// components, x fastest; dims and the box given x first) under `group`
/// (collective through dxpl; a rank with an empty box writes nothing).
void write_box(hid_t group, const char* name, const float* data, const int global[3],
               const int lo[3], const int count[3], int components, hid_t dxpl);

/// \brief Number of rows of dataset `name`, or -1 when it is missing.
long long rows(hid_t file, const std::string& name);

void write_attribute(hid_t obj, const char* name, hid_t type, const void* value);
/// \brief An attribute of rows x cols values (cols 1: a list).
void write_array_attribute(hid_t obj, const char* name, hid_t type, const void* values,
                           hsize_t rows, hsize_t cols = 1);
/// \brief The values of an array attribute, or nothing when it is missing.
template <class T>
std::vector<T> read_array_attribute(hid_t obj, const char* name, hid_t type) {
  std::vector<T> v;
  if (H5Aexists(obj, name) <= 0) return v;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  hid_t sp = H5Aget_space(a);
  v.resize(H5Sget_simple_extent_npoints(sp));
  H5Aread(a, type, v.data());
  H5Sclose(sp);
  H5Aclose(a);
  return v;
}
void write_string(hid_t obj, const char* name, const std::string& value);
/// \brief False when the attribute is missing.
bool read_attribute(hid_t obj, const char* name, hid_t type, void* value);
bool read_string(hid_t obj, const char* name, std::string& value);

/// \brief A checksum of rows [offset, offset + n) of a dataset of `row_bytes` bytes a
/// row, `data` holding those rows: the wrapping sum over the rows of a hash of the
/// row's bytes and its global index. The sums of any split of a dataset's rows add
/// up to the whole's, so ranks sum their own rows on any rank count.
std::uint64_t row_checksum(const void* data, long long offset, long long n, size_t row_bytes);

/// \brief Datasets' checksums summed over the ranks: every rank adds its part of
/// each dataset in the same order (a rank holding none of it adds 0).
struct Checksums {
  std::vector<std::string> names;
  std::vector<std::uint64_t> sums;
  void add(const std::string& name, std::uint64_t partial);
  /// The sums over the ranks of comm (collective).
  void reduce(MPI_Comm comm);
  /// Writes each sum as the attribute "checksum" of its dataset (collective).
  void write(hid_t file) const;
  /// The first dataset whose stored "checksum" differs from its sum, with both
  /// in words; "" when all agree (a dataset without the attribute is not checked).
  std::string mismatch(hid_t file) const;
};

/// \brief write_rows of one particle column (a vector of rows) under `group`,
/// its rows' checksum added to `sums` as "/particles/NAME": what frames and
/// checkpoints both write, and what their readers verify.
template <class Column>
void write_checked_rows(hid_t group, const char* name, hid_t type, const Column& col,
                        long long total, long long offset, long long n, int cols, hid_t dxpl,
                        Checksums& sums) {
  write_rows(group, name, type, col.data(), total, offset, n, cols, dxpl);
  sums.add(std::string("/particles/") + name, row_checksum(col.data(), offset, n, sizeof(col[0])));
}

/// \brief Opens a file for parallel access on comm (create: truncate).
hid_t open_parallel(const std::string& path, MPI_Comm comm, bool create);

}  // namespace floe::h5
