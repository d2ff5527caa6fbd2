// Halo exchange of grid fields between neighbouring ranks, in rounds. Built once
// from the decomposition and the grid's index space. A round moves any number
// of fields at once: one kernel packs every field's boxes for every neighbour
// into one buffer, all receives and sends are posted together and waited for
// once, one kernel unpacks. gather copies owned values into the neighbours'
// ghost layers, straight to each of the up to 26 neighbours (faces, edges and
// corners), so no axis waits for another; scatter_add adds ghost contributions
// (after p2g) into their owners the same way; the near forms move the one
// ghost layer beside the box alone. gather_faces moves the one ghost layer a
// 7-point stencil reads, to the 6 face neighbours only (the pressure solver's
// exchanges). A field may travel narrower than it is stored (HaloField).
//
// On the GPU the buffers go to MPI from host staging (Debian's Open MPI is not
// CUDA-aware), or straight from device memory where the MPI library says it is
// CUDA-aware (MPIX_Query_cuda_support); FLOE_CUDA_AWARE=0 or 1 forces either.
// On the CPU backend MPI reads the pack buffer itself.
#pragma once
#include <mpi.h>

#include <initializer_list>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "decomposition/decomposition.hpp"
#include "backend/array.hpp"
#include "model/grid.hpp"

namespace floe {

/// \brief Whether MPI may be handed device memory: FLOE_CUDA_AWARE=0/1 forces it,
/// else the library is asked (Open MPI's extension), else no.
bool mpi_takes_device_memory();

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
  /// \brief The axis a box's rows are packed along: the first longer than one
  /// cell (a face layer is one cell thick along its normal).
  FLOE_HD int row_axis() const { return hi[0] - lo[0] > 1 ? 0 : (hi[1] - lo[1] > 1 ? 1 : 2); }
};

/// \brief One field of a round: its storage, the size of one element, and the
/// size it travels in (`wire`): its own, or narrower where the receiver needs
/// no more (marks, a preconditioner's iterate).
struct HaloField {
  char* data;
  int bytes;  // 4 (int) or 8 (double)
  int wire;   // bytes; 1: an int mark in [0, 255]; 4 with bytes 8: a double as a float
  bool centres = false;  // a cell-centred field: see at_centres
  template <class T>
  HaloField(Array<T>& a)
      : data(reinterpret_cast<char*>(a.data())), bytes(int(sizeof(T))), wire(bytes) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8, "4- or 8-byte elements");
  }
  /// \brief A cell-centred field in a deep gather: kGhost layers past the box's
  /// high side as past its low side, not the kGhost + 1 the face grids keep there
  /// (their extra one is the box's high face). What the stages read of a cell
  /// field lies kGhost cells from the box at most, as of a face field kGhost faces.
  static HaloField at_centres(HaloField f) {
    f.centres = true;
    return f;
  }
  /// \brief Marks (ints in [0, 255]) sent as one byte each: a quarter of the bytes, the same values.
  static HaloField marks(Array<int>& a) {
    HaloField f(a);
    f.wire = 1;
    return f;
  }
  /// \brief Doubles sent rounded to floats: half the bytes, for what tolerates a
  /// relative change of 6e-8. In a sum (scatter_add) each neighbour's
  /// contribution is rounded so; the owner's own stays exact.
  static HaloField single(Array<double>& a) {
    HaloField f(a);
    f.wire = 4;
    return f;
  }
};

/// \brief A stretch of a round's buffer: one field's box for one neighbour.
struct HaloSegment {
  Index first;  // its first element among all the round's elements
  Index count;
  Index offset;  // bytes into the buffer
  LocalBox box;
  char* field;
  int bytes;  // in the field
  int wire;   // in the buffer (HaloField::wire)
};

class Halo {
 public:
  Halo() = default;
  Halo(const Exec& ex, const Decomposition& dec, const GridView& view);
  /// \brief Face rounds only, over a storage of `ghost` layers on every side
  /// (view.lo = 0, view.hi = the owned counts, view.ex = the storage's): the
  /// coarse levels of the pressure solver.
  static Halo faces(const Exec& ex, const Decomposition& dec, const GridView& view, int ghost);

  /// \brief Owned values → neighbours' ghost layers (kGhost deep), every field in one round.
  void gather(std::initializer_list<HaloField> fields);
  /// \brief Ghost-layer contributions → added into their owners' values (doubles), one round.
  void scatter_add(std::initializer_list<HaloField> fields);
  /// \brief scatter_add of the one ghost layer beside the box alone: all that
  /// a trilinear splat of particles in owned cells writes (a cell centre's
  /// stencil reaches one cell past the particle's, a face's the face above),
  /// for a quarter of the bytes. Deeper ghost layers must hold nothing to add.
  void scatter_add_near(std::initializer_list<HaloField> fields);
  /// \brief The one ghost layer beside the box alone, from all 26 neighbours:
  /// all that a trilinear sample at a particle in an owned cell reads (a cell
  /// centre's stencil one cell past the particle's, a face's the face above).
  void gather_near(std::initializer_list<HaloField> fields);
  /// \brief The one ghost layer across each face of the box, from the 6 face
  /// neighbours: all that a 7-point stencil reads (one round).
  void gather_faces(std::initializer_list<HaloField> fields);

  /// \brief gather_faces in two halves, so that work that reads no ghost cell
  /// runs while the round travels: start packs and sends (the receives posted),
  /// finish waits and unpacks. One round in flight at a time.
  void start_faces(std::initializer_list<HaloField> fields);
  void finish();

  /// \brief Staging through host memory (false: MPI reads the pack buffers).
  bool staged() const { return staged_; }
  /// \brief How the rounds reach MPI, and why (the run's header prints it).
  std::string path() const;
  /// \brief Forces the staged or the direct path (tests: both give the same ghosts).
  void set_staged(bool s) { staged_ = s; }
  /// \brief Staged rounds of up to `bytes` (sent and received together) have
  /// their kernels read and write the pinned staging, with no copies (tests:
  /// every path gives the same ghosts; FLOE_HALO_MAPPED_BYTES sets it for a run).
  void set_mapped_bytes(Index bytes) { mapped_bytes_ = bytes; }
  /// \brief Staged rounds on the device signal through pinned numbers instead
  /// of synchronizing it (tests: the same ghosts). A run takes it where each rank
  /// has its GPU to itself; FLOE_HALO_TRIGGERED=0 or 1 forces either.
  void set_triggered(bool on);

 private:
  /// One neighbour of a plan: what goes to it and where what comes from it goes.
  struct Link {
    int peer = MPI_PROC_NULL;
    int send_tag = 0, recv_tag = 0;
    int dir[3] = {0, 0, 0};  // towards the peer
    LocalBox send, recv;
  };
  enum Plan { kGather, kScatter, kScatterNear, kGatherNear, kFaces };
  /// Where a round's fields go in its buffers: per neighbour, every field's
  /// box, 8-byte aligned; the send segments first, then the receive segments.
  /// Built once per plan and set of fields, and kept (on the GPU a round then
  /// starts with no upload).
  struct Layout {
    Plan plan;
    std::vector<std::pair<const char*, int>> fields;  // data; centres x 256 + size x 16 + wire
    Array<HaloSegment> segments;
    std::vector<Index> send_at, recv_at;  // each neighbour's first byte, then the end
    Index elements[2] = {0, 0}, bytes[2] = {0, 0};
    int nsend = 0, nseg = 0;
  };
  /// Both plans over kGhost layers (deep) or the face plan alone over `ghost` layers.
  Halo(const Exec& ex, const Decomposition& dec, const GridView& view, int ghost, bool deep);
  void build(const Decomposition& dec, int ghost, bool deep);
  const Layout& layout(Plan plan, std::initializer_list<HaloField> fields);
  void round(Plan plan, std::initializer_list<HaloField> fields, bool add);
  /// `queued`: the unpack is queued before MPI (round's), behind a wait for the host.
  void start(Plan plan, std::initializer_list<HaloField> fields, bool add, bool queued = false);
  /// The copy in (staged, not mapped) and the unpack of a round's received bytes.
  void unpack(const Layout& l, bool mapped, bool add);
  const std::vector<Link>& links(Plan plan) const {
    if (plan == kGather) return gather_;
    if (plan == kScatter) return scatter_;
    if (plan == kGatherNear) return gather_near_;
    return plan == kScatterNear ? scatter_near_ : faces_;
  }

  Exec ex_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::shared_ptr<comm::Clock> clock_;  // the decomposition's
  GridView view_{};
  bool staged_ = false;
  Index mapped_bytes_ = 0;  // staged rounds up to this size skip the copies
  // Staged rounds signal the launch stream and the host through two numbers in
  // pinned memory instead of synchronizing the device (FLOE_HALO_TRIGGERED):
  // flags_[0] the pack is out, flags_[1] the received bytes are in.
  bool triggered_ = false;
  bool triggered_by_env_ = false;  // FLOE_HALO_TRIGGERED chose it, not the GPU's sharing
  PinnedBuffer flags_;
  std::uint64_t seq_ = 0;
  std::vector<Link> gather_, scatter_, scatter_near_, gather_near_, faces_;
  std::vector<Layout> layouts_;  // the newest last; at most kLayouts
  // The round in flight between start and finish.
  const Layout* pending_ = nullptr;
  bool pending_add_ = false;
  bool pending_mapped_ = false;  // its kernels read the pinned staging itself
  bool pending_queued_ = false;  // its unpack waits on the launch stream for flags_[1]
  std::vector<MPI_Request> requests_;
  Array<char> dev_send_, dev_recv_;
  PinnedBuffer host_send_, host_recv_;  // staging (staged_ only)
};

}  // namespace floe
