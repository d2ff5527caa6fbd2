// Prefix sums on the rank's backend.
#pragma once
#include "backend/array.hpp"
#include "backend/exec.hpp"

namespace floe {

/// \brief In place, a[i] becomes a[0] + ... + a[i-1] (a[0] becomes 0); returns
/// the sum of all of a. CUB's device scan on the GPU, so a grid-sized count
/// array does not travel to the host and back.
Index exclusive_scan(const Exec& ex, Array<int>& a);

/// \brief The i in [0, n) with keep(i), in increasing order (a stream
/// compaction: flags, their prefix sum, then each kept i to its place).
template <class Keep>
Array<int> indices_where(const Exec& ex, Index n, Keep keep) {
  Array<int> at(ex, n + 1);
  int* flag = at.data();
  parallel_for(
      ex, n + 1, FLOE_LAMBDA(Index i) { flag[i] = i < n && keep(i) ? 1 : 0; });
  Index total = exclusive_scan(ex, at);
  Array<int> out(ex, total);
  int* o = out.data();
  const int* pos = at.data();
  parallel_for(
      ex, n, FLOE_LAMBDA(Index i) {
        if (pos[i + 1] != pos[i]) o[pos[i]] = int(i);
      });
  return out;
}

/// \brief The entries of `list` (indices) whose value c has keep(c), in their
/// order: a compaction over the list, not over the range its values index.
template <class Keep>
Array<int> entries_where(const Exec& ex, const Array<int>& list, Keep keep) {
  const int* li = list.data();
  Array<int> out = indices_where(
      ex, list.size(), FLOE_LAMBDA(Index j) { return keep(Index(li[j])); });
  int* o = out.data();
  parallel_for(
      ex, out.size(), FLOE_LAMBDA(Index j) { o[j] = li[o[j]]; });
  return out;
}

}  // namespace floe
