// Communication graph of §2.3: weighted adjacency A = [a_ij] (a_ij > 0 iff UAV i receives from
// UAV j, a_ii = 0), in-degree matrix D, Laplacian L = D - A (Eq. 34), neighbour sets N_i and the
// spanning-tree condition of assumption 3. Used at set-up; nothing here runs in a control step.
//
// Two forms: CommunicationGraph holds the dense n x n matrix (O(n^2) memory, what Eq. 34 needs);
// SparseGraph holds only the entries a_ij > 0 as per-UAV link lists (compressed rows, O(n + e)),
// which is what set-up, validation and the run metrics work from.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "iapf/types.hpp"
#include "iapf/validation.hpp"

namespace iapf {

template <class S>
using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

/// One entry a_ij > 0 of a SparseGraph: UAV i (0-based) receives from UAV j with weight a_ij and
/// expected distance d_uij [m].
template <class S>
struct SparseEntry {
  std::size_t i = 0, j = 0;
  S weight = S(0);
  S expected_distance = S(0);
};

/// The entries a_ij > 0 (i != j) of an n x n adjacency matrix as compressed rows: row i lists UAV
/// i's in-links (the j it receives from) in ascending j, each with its weight and expected
/// distance. O(n + e) memory; built once in O(n + e log e). The spanning-tree check is O(n + e).
template <class S>
class SparseGraph {
 public:
  struct Link {
    std::size_t j = 0;  ///< the sender (0-based)
    S weight = S(0);    ///< a_ij > 0
    S expected_distance = S(0);
  };

  SparseGraph() = default;
  /// Entries outside [0, n), on the diagonal or with !(weight > 0) are left out; of entries with
  /// the same (i, j) only the first is kept.
  SparseGraph(std::size_t n, std::vector<SparseEntry<S>> entries) : start_(n + 1, 0) {
    entries.erase(std::remove_if(entries.begin(), entries.end(),
                                 [n](const SparseEntry<S>& e) {
                                   return e.i >= n || e.j >= n || e.i == e.j || !(e.weight > S(0));
                                 }),
                  entries.end());
    std::stable_sort(entries.begin(), entries.end(),
                     [](const SparseEntry<S>& a, const SparseEntry<S>& b) {
                       return a.i < b.i || (a.i == b.i && a.j < b.j);
                     });
    entries.erase(std::unique(entries.begin(), entries.end(),
                              [](const SparseEntry<S>& a, const SparseEntry<S>& b) {
                                return a.i == b.i && a.j == b.j;
                              }),
                  entries.end());
    links_.reserve(entries.size());
    for (const SparseEntry<S>& e : entries) {
      ++start_[e.i + 1];
      links_.push_back({e.j, e.weight, e.expected_distance});
    }
    for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
  }

  /// From a dense matrix (O(n^2) scan): a_ij > 0, i != j; `distance(i, j)` gives d_uij.
  template <class Distance>
  static SparseGraph from_dense(const MatrixX<S>& a, Distance&& distance) {
    const std::size_t n = static_cast<std::size_t>(a.rows() < a.cols() ? a.rows() : a.cols());
    std::vector<SparseEntry<S>> entries;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const S w = a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        if (i != j && w > S(0)) entries.push_back({i, j, w, distance(i, j)});
      }
    return SparseGraph(n, std::move(entries));
  }
  static SparseGraph from_dense(const MatrixX<S>& a) {
    return from_dense(a, [](std::size_t, std::size_t) { return S(0); });
  }

  std::size_t size() const noexcept { return start_.empty() ? 0 : start_.size() - 1; }
  /// Number of entries a_ij > 0 (an undirected link counts twice, once per direction).
  std::size_t entry_count() const noexcept { return links_.size(); }
  /// UAV i's in-links, ascending j.
  Span<const Link> links(std::size_t i) const noexcept {
    return Span<const Link>(links_.data() + start_[i], start_[i + 1] - start_[i]);
  }
  /// The entry a_ij, or nullptr when a_ij = 0 (binary search in row i).
  const Link* find(std::size_t i, std::size_t j) const noexcept {
    const Link* b = links_.data() + start_[i];
    const Link* e = links_.data() + start_[i + 1];
    const Link* it =
        std::lower_bound(b, e, j, [](const Link& l, std::size_t k) { return l.j < k; });
    return it != e && it->j == j ? it : nullptr;
  }
  S weight(std::size_t i, std::size_t j) const noexcept {
    const Link* l = find(i, j);
    return l ? l->weight : S(0);
  }
  /// a_ab > 0 or a_ba > 0.
  bool linked(std::size_t a, std::size_t b) const noexcept {
    return find(a, b) != nullptr || find(b, a) != nullptr;
  }
  /// a_ij = a_ji for every entry (weights compared exactly).
  bool is_symmetric() const noexcept {
    for (std::size_t i = 0; i < size(); ++i)
      for (const Link& l : links(i))
        if (weight(l.j, i) != l.weight) return false;
    return true;
  }

  /// The pairs (a, b), a < b, with a_ab > 0 or a_ba > 0, sorted lexicographically.
  std::vector<std::pair<std::size_t, std::size_t>> undirected_edges() const {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    out.reserve(links_.size());
    for (std::size_t i = 0; i < size(); ++i)
      for (const Link& l : links(i)) out.emplace_back(std::min(i, l.j), std::max(i, l.j));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /// Assumption 3 (see CommunicationGraph::spanning_tree_root): the smallest root UAV from which
  /// information reaches every UAV along edges j -> i with a_ij > 0, or -1. O(n + e): the vertex
  /// that finishes last in a depth-first search along j -> i lies in a source component of the
  /// condensation; it is a root iff a search from it reaches everyone, and then the roots are
  /// exactly the UAVs that reach it (a search along i -> j, i.e. the in-links).
  /// `undirected`: the caller knows a_ij = a_ji, and one search from UAV 0 decides.
  long spanning_tree_root(bool undirected = false) const {
    const std::size_t n = size();
    if (n == 0) return -1;
    // Out-links j -> i (the transpose of the rows).
    std::vector<std::size_t> out_start(n + 1, 0), out(links_.size());
    for (const Link& l : links_) ++out_start[l.j + 1];
    for (std::size_t j = 0; j < n; ++j) out_start[j + 1] += out_start[j];
    {
      std::vector<std::size_t> fill(out_start.begin(), out_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        for (const Link& l : links(i)) out[fill[l.j]++] = i;
    }
    const auto out_links = [&](std::size_t j, std::vector<std::size_t>& next) {
      for (std::size_t k = out_start[j]; k < out_start[j + 1]; ++k) next.push_back(out[k]);
    };
    const auto in_links = [&](std::size_t i, std::vector<std::size_t>& next) {
      for (const Link& l : links(i)) next.push_back(l.j);
    };
    std::vector<char> seen(n, 0);
    std::vector<std::size_t> stack, next;
    // Marks everything reachable from `root`; returns how many and the smallest.
    const auto search = [&](std::size_t root, const auto& step) {
      std::fill(seen.begin(), seen.end(), 0);
      stack.assign(1, root);
      seen[root] = 1;
      std::size_t count = 1, smallest = root;
      while (!stack.empty()) {
        const std::size_t v = stack.back();
        stack.pop_back();
        next.clear();
        step(v, next);
        for (std::size_t w : next)
          if (!seen[w]) {
            seen[w] = 1;
            ++count;
            smallest = w < smallest ? w : smallest;
            stack.push_back(w);
          }
      }
      return std::make_pair(count, smallest);
    };
    std::size_t candidate = 0;
    if (!undirected) {
      // Iterative depth-first search over all vertices; `candidate` = the last to finish.
      std::vector<std::size_t> edge(n, 0);
      std::fill(seen.begin(), seen.end(), 0);
      for (std::size_t s = 0; s < n; ++s) {
        if (seen[s]) continue;
        seen[s] = 1;
        stack.assign(1, s);
        while (!stack.empty()) {
          const std::size_t v = stack.back();
          if (out_start[v] + edge[v] < out_start[v + 1]) {
            const std::size_t w = out[out_start[v] + edge[v]++];
            if (!seen[w]) {
              seen[w] = 1;
              stack.push_back(w);
            }
          } else {
            candidate = v;
            stack.pop_back();
          }
        }
      }
    }
    if (search(candidate, out_links).first != n) return -1;
    if (undirected) return 0;
    return static_cast<long>(search(candidate, in_links).second);
  }
  bool has_spanning_tree(bool undirected = false) const {
    return size() > 0 && spanning_tree_root(undirected) >= 0;
  }

 private:
  std::vector<std::size_t> start_;  ///< row i: links_[start_[i] .. start_[i + 1])
  std::vector<Link> links_;
};

template <class S>
class CommunicationGraph {
 public:
  CommunicationGraph() = default;
  /// `adjacency(i, j)` = a_ij. Not validated here: see validate().
  explicit CommunicationGraph(MatrixX<S> adjacency) : a_(std::move(adjacency)) {}

  std::size_t size() const noexcept { return static_cast<std::size_t>(a_.rows()); }
  const MatrixX<S>& adjacency() const noexcept { return a_; }
  S weight(std::size_t i, std::size_t j) const noexcept { return a_(i, j); }

  /// In-degree matrix D: d_ii = sum_j a_ij (§2.3).
  MatrixX<S> degree() const { return a_.rowwise().sum().asDiagonal(); }

  /// Laplacian L = D - A, Eq. (34).
  MatrixX<S> laplacian() const { return degree() - a_; }

  /// N_i: the UAVs j with a_ij > 0, i.e. those UAV i receives information from.
  std::vector<std::size_t> neighbours(std::size_t i) const {
    std::vector<std::size_t> out;
    for (std::size_t j = 0; j < size(); ++j)
      if (a_(i, j) > S(0)) out.push_back(j);
    return out;
  }

  bool is_symmetric() const noexcept { return a_ == a_.transpose(); }

  /// Assumption 3: there is a directed spanning tree, i.e. some root UAV from which information
  /// reaches every UAV along edges j -> i with a_ij > 0. For an undirected graph this is
  /// connectivity. Returns the smallest root, or -1 when there is none. O(n^2) (the scan of the
  /// matrix), then SparseGraph's O(n + e) search.
  long spanning_tree_root() const {
    if (a_.rows() != a_.cols()) return -1;
    return SparseGraph<S>::from_dense(a_).spanning_tree_root();
  }
  bool has_spanning_tree() const { return size() > 0 && spanning_tree_root() >= 0; }

  /// Every problem with the matrix, each with the entry as a path suffix ("[1][2]"): not square,
  /// negative or non-finite weights, non-zero diagonal, asymmetric when `undirected`, no spanning
  /// tree (path suffix empty).
  ConfigIssues validate(bool undirected) const { return validate(a_, undirected); }

  /// The same for a matrix the caller holds (no copy): O(n^2), strings only for problems.
  static ConfigIssues validate(const MatrixX<S>& a, bool undirected) {
    ConfigIssues errors;
    if (a.rows() != a.cols()) {
      errors.push_back({"", "must be square, got " + std::to_string(a.rows()) + " x " +
                                std::to_string(a.cols())});
      return errors;
    }
    const auto at = [](std::size_t i, std::size_t j) {
      return "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
    };
    const auto n = static_cast<std::size_t>(a.rows());
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const S w = a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        const S w_ji = a(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i));
        if (!std::isfinite(w) || w < S(0))
          errors.push_back(
              {at(i, j), "weights must be finite and >= 0, got " + detail::format_value(w)});
        else if (i == j && w != S(0))
          errors.push_back(
              {at(i, j), "the diagonal must be 0 (a_ii = 0), got " + detail::format_value(w)});
        else if (undirected && j > i && w != w_ji)
          errors.push_back({at(i, j), "an undirected graph needs a_ij = a_ji, got " +
                                          detail::format_value(w) + " and " +
                                          detail::format_value(w_ji) + " at " + at(j, i)});
      }
    if (errors.empty() && !(n > 0 && SparseGraph<S>::from_dense(a).has_spanning_tree(undirected)))
      errors.push_back({"",
                        "the graph has no spanning tree (assumption 3): some UAV receives "
                        "no information from the others"});
    return errors;
  }

 private:
  MatrixX<S> a_;
};

}  // namespace iapf
