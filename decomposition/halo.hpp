// Halo exchange of grid fields between neighbouring ranks. Built once from the
// decomposition and the grid's index space; gather copies owned values into the
// neighbours' ghost layers, scatter_add adds ghost contributions (after p2g) into
// their owners. Both go axis by axis (x, y, z), which reaches edge and corner
// neighbours through the face neighbours. Buffers are packed on the backend and
// sent from host staging (Debian's Open MPI is not CUDA-aware).
#pragma once
#include <mpi.h>

#include <vector>

#include "decomposition/decomposition.hpp"
#include "floe/array.hpp"
#include "floe/grid.hpp"

namespace floe {

/// \brief A box of local indices [lo, hi) of the grid's extent.
struct LocalBox {
  int lo[3], hi[3];
  FLOE_HD Index count() const { return Index(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]); }
  /// \brief The field index of element l of the box packed x-fastest.
  FLOE_HD Index field_index(const GridView& v, Index l) const {
    int nx = hi[0] - lo[0], ny = hi[1] - lo[1];
    int i = lo[0] + int(l % nx), j = lo[1] + int((l / nx) % ny),
        k = lo[2] + int(l / (Index(nx) * ny));
    return (Index(k) * v.ex[1] + j) * v.ex[0] + i;
  }
};

class Halo {
 public:
  Halo() = default;
  Halo(const Exec& ex, const Decomposition& dec, const GridView& view);

  /// \brief Owned values → neighbours' ghost layers.
  template <class T>
  void gather(Array<T>& field);
  /// \brief Ghost-layer contributions → added into their owners' values.
  void scatter_add(Array<double>& field);

 private:
  struct Exchange {
    int axis = 0;
    int peer[2] = {MPI_PROC_NULL, MPI_PROC_NULL};  // low, high neighbour
    LocalBox send[2], recv[2];
  };
  void build(const Decomposition& dec);
  template <class T>
  void exchange(Array<T>& field, const Exchange& e, bool add);

  Exec ex_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  GridView view_{};
  std::vector<Exchange> gather_, scatter_;
  Array<char> dev_send_[2], dev_recv_[2];
  std::vector<char> host_send_[2], host_recv_[2];
};

/// \brief Copies a box of a field to a packed buffer (pack) or back (unpack, optionally adding).
template <class T>
void pack_box(const Exec& ex, const GridView& v, const T* field, const LocalBox& b, T* buf);
template <class T>
void unpack_box(const Exec& ex, const GridView& v, T* field, const LocalBox& b, const T* buf,
                bool add);

}  // namespace floe
