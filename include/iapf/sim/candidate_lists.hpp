// Per-UAV candidate lists with a skin (Verlet lists), for the simulator's sensing and obstacle
// passes: instead of a grid query per UAV and step, each UAV keeps the bodies that were within
// its query radius plus a skin when the lists were built, and the exact tests run over that
// list, until some body may have moved more than the skin allows (then every list is rebuilt
// from the grids). The lists are supersets of what a grid query would hand out, in increasing
// index order, so every result is the same bits (tested against the grids and all pairs).
//
// Storage is by work chunk: the UAVs a chunk of the parallel pass handles write their lists into
// that chunk's buffer, so rebuilding in parallel needs no lock and no allocation. Capacities
// are fixed after the first build (in the simulator's constructor: twice what it used, plus
// room); a UAV whose list does not fit at a later rebuild is marked unlisted and served by the
// grid query until the next rebuild. A step never allocates.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "iapf/types.hpp"

namespace iapf {

class CandidateLists {
 public:
  /// n UAVs in `chunks` chunks. Lists may grow until freeze().
  void reset(std::size_t n, std::size_t chunks) {
    buffers_.assign(chunks, {});
    used_.assign(chunks, 0);
    overflows_.assign(chunks, 0);
    begin_.assign(n, 0);
    size_.assign(n, kUnlisted);
    chunk_of_.assign(n, 0);
    frozen_ = false;
  }

  /// Fixes every chunk's capacity at twice its current use plus `slack` entries: from now on
  /// nothing allocates (a list that does not fit is dropped, see store()).
  void freeze(std::size_t slack) {
    for (std::size_t c = 0; c < buffers_.size(); ++c) {
      buffers_[c].resize(std::max<std::size_t>(2 * used_[c] + slack, buffers_[c].size()));
      buffers_[c].shrink_to_fit();
    }
    frozen_ = true;
  }

  /// Chunk c starts a rebuild: its buffer is rewritten from the start.
  void begin_chunk(std::size_t c) noexcept { used_[c] = 0; }

  /// Stores UAV i's list (ids in increasing order) in chunk c. false when it does not fit a
  /// frozen buffer: UAV i is then unlisted until the next rebuild.
  bool store(std::size_t c, std::size_t i, const std::uint32_t* ids, std::size_t count) {
    std::vector<std::uint32_t>& b = buffers_[c];
    if (used_[c] + count > b.size()) {
      if (frozen_) {
        size_[i] = kUnlisted;
        ++overflows_[c];
        return false;
      }
      b.resize(std::max<std::size_t>(2 * b.size(), used_[c] + count));
    }
    std::copy(ids, ids + count, b.begin() + static_cast<std::ptrdiff_t>(used_[c]));
    begin_[i] = static_cast<std::uint32_t>(used_[c]);
    size_[i] = static_cast<std::uint32_t>(count);
    chunk_of_[i] = static_cast<std::uint32_t>(c);
    used_[c] += count;
    return true;
  }

  /// Marks UAV i unlisted (e.g. at a non-finite position).
  void drop(std::size_t i) noexcept { size_[i] = kUnlisted; }

  bool listed(std::size_t i) const noexcept { return size_[i] != kUnlisted; }
  /// How many lists did not fit their frozen buffer so far (each served by the grids instead).
  std::size_t overflows() const noexcept {
    std::size_t total = 0;
    for (std::size_t v : overflows_) total += v;
    return total;
  }
  /// UAV i's list (listed(i) must hold).
  Span<const std::uint32_t> list(std::size_t i) const noexcept {
    return Span<const std::uint32_t>(buffers_[chunk_of_[i]].data() + begin_[i], size_[i]);
  }

 private:
  static constexpr std::uint32_t kUnlisted = 0xffffffffu;
  std::vector<std::vector<std::uint32_t>> buffers_;
  std::vector<std::size_t> used_, overflows_;
  std::vector<std::uint32_t> begin_, size_, chunk_of_;
  bool frozen_ = false;
};

}  // namespace iapf
