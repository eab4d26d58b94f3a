// Communication graph of §2.3: weighted adjacency A = [a_ij] (a_ij > 0 iff UAV i receives from
// UAV j, a_ii = 0), neighbour sets N_i and the spanning-tree condition of assumption 3. Used at
// set-up; nothing here runs in a control step.
//
// One form: SparseGraph holds only the entries a_ij > 0 as per-UAV link lists (compressed rows,
// O(n + e)), built from the edge list GraphEdge (Scenario::edges). A dense n x n matrix is an input
// form only: validate_adjacency() checks it and edges_from_adjacency() turns it into edges; the
// Laplacian L = D - A of Eq. 34 is SparseGraph::laplacian(), a dense matrix for analysis.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "iapf/controller.hpp"  // Link
#include "iapf/types.hpp"
#include "iapf/validation.hpp"

namespace iapf {

template <class S>
using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

namespace detail {
template <class T>
struct Identity {  // std::type_identity (C++20): keeps a parameter out of template deduction
  using type = T;
};
}  // namespace detail

/// One link of the graph as an edge list (Scenario::edges): a_ij = weight, i.e. UAV i receives from
/// UAV j (the entry (i, j) of the adjacency matrix A). Indices are 0-based (UAV k has id k + 1;
/// the YAML form graph.edges uses the 1-based ids). In an undirected graph the edge also sets
/// a_ji = weight, and each undirected link is listed once (j-i after i-j is a duplicate).
template <class S>
struct GraphEdge {
  std::size_t i = 0;  ///< receiver (0-based)
  std::size_t j = 0;  ///< sender (0-based)
  S weight = S(1);    ///< a_ij > 0 (finite)
  /// d_uij [m] (and d_uji when undirected). Empty: ||x'_i - x'_j|| from the formation offsets.
  std::optional<S> expected_distance;
};

/// The entries a_ij > 0 (i != j) of the graph as compressed rows: row i lists UAV i's in-links as
/// Link (the controller's link type), in ascending sender. Here Link::neighbour is the sender's
/// 0-based index j (a UAV id is j + 1: see make_setup()), Link::weight a_ij and
/// Link::expected_distance d_uij. O(n + e) memory; built once in O(n + e log e). The
/// spanning-tree check is O(n + e). At most INT_MAX UAVs (Link::neighbour is an int).
template <class S>
class SparseGraph {
 public:
  /// One entry: (receiver i, its link from sender j = link.neighbour).
  using Entry = std::pair<std::size_t, Link<S>>;

  SparseGraph() = default;
  /// Entries with an index outside [0, n), on the diagonal or with !(weight > 0) are left out; of
  /// entries with the same (i, j) only the first is kept.
  SparseGraph(std::size_t n, std::vector<Entry> entries) : start_(n + 1, 0) {
    entries.erase(std::remove_if(entries.begin(), entries.end(),
                                 [n](const Entry& e) {
                                   return e.first >= n || e.second.neighbour < 0 ||
                                          sender(e.second) >= n || e.first == sender(e.second) ||
                                          !(e.second.weight > S(0));
                                 }),
                  entries.end());
    std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
      return a.first < b.first || (a.first == b.first && a.second.neighbour < b.second.neighbour);
    });
    entries.erase(std::unique(entries.begin(), entries.end(),
                              [](const Entry& a, const Entry& b) {
                                return a.first == b.first &&
                                       a.second.neighbour == b.second.neighbour;
                              }),
                  entries.end());
    links_.reserve(entries.size());
    for (const Entry& e : entries) {
      ++start_[e.first + 1];
      links_.push_back(e.second);
    }
    for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
  }

  /// From an edge list: each edge gives a_ij (and a_ji when `undirected`) with its expected
  /// distance, or `distance(i, j)` when it has none. Edges with an index outside [0, n) or on the
  /// diagonal are left out (before `distance` is called), then as above.
  template <class Distance>
  SparseGraph(std::size_t n, const std::vector<GraphEdge<S>>& edges, bool undirected,
              Distance&& distance)
      : SparseGraph(n, entries_of(n, edges, undirected, distance)) {}
  /// The same, with d_uij = 0 for edges without an expected distance.
  SparseGraph(std::size_t n, const std::vector<GraphEdge<S>>& edges, bool undirected = false)
      : SparseGraph(n, edges, undirected, [](std::size_t, std::size_t) { return S(0); }) {}

  /// The sender's 0-based index of a link of this graph.
  static std::size_t sender(const Link<S>& l) noexcept {
    return static_cast<std::size_t>(l.neighbour);
  }

  std::size_t size() const noexcept { return start_.empty() ? 0 : start_.size() - 1; }
  /// Number of entries a_ij > 0 (an undirected link counts twice, once per direction).
  std::size_t entry_count() const noexcept { return links_.size(); }
  /// UAV i's in-links, ascending sender.
  Span<const Link<S>> links(std::size_t i) const noexcept {
    return Span<const Link<S>>(links_.data() + start_[i], start_[i + 1] - start_[i]);
  }
  /// The entry a_ij, or nullptr when a_ij = 0 (binary search in row i).
  const Link<S>* find(std::size_t i, std::size_t j) const noexcept {
    const Link<S>* b = links_.data() + start_[i];
    const Link<S>* e = links_.data() + start_[i + 1];
    const Link<S>* it = std::lower_bound(
        b, e, j, [](const Link<S>& l, std::size_t k) { return sender(l) < k; });
    return it != e && sender(*it) == j ? it : nullptr;
  }
  S weight(std::size_t i, std::size_t j) const noexcept {
    const Link<S>* l = find(i, j);
    return l ? l->weight : S(0);
  }
  /// a_ab > 0 or a_ba > 0.
  bool linked(std::size_t a, std::size_t b) const noexcept {
    return find(a, b) != nullptr || find(b, a) != nullptr;
  }
  /// a_ij = a_ji for every entry (weights compared exactly).
  bool is_symmetric() const noexcept {
    for (std::size_t i = 0; i < size(); ++i)
      for (const Link<S>& l : links(i))
        if (weight(sender(l), i) != l.weight) return false;
    return true;
  }

  /// The pairs (a, b), a < b, with a_ab > 0 or a_ba > 0, sorted lexicographically.
  std::vector<std::pair<std::size_t, std::size_t>> undirected_edges() const {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    out.reserve(links_.size());
    for (std::size_t i = 0; i < size(); ++i)
      for (const Link<S>& l : links(i))
        out.emplace_back(std::min(i, sender(l)), std::max(i, sender(l)));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /// The Laplacian L = D - A of Eq. 34, D the in-degree matrix (d_ii = sum_j a_ij, §2.3), as a
  /// dense n x n matrix. Analysis only, O(n^2) memory and time: nothing at set-up or in a control
  /// step needs it (the consensus term sums over the links, Eq. 25).
  MatrixX<S> laplacian() const {
    const auto n = static_cast<Eigen::Index>(size());
    MatrixX<S> L = MatrixX<S>::Zero(n, n);
    for (std::size_t i = 0; i < size(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      S degree = S(0);
      for (const Link<S>& l : links(i)) {
        L(ii, static_cast<Eigen::Index>(sender(l))) = -l.weight;
        degree += l.weight;
      }
      L(ii, ii) = degree;
    }
    return L;
  }

  /// Assumption 3: there is a directed spanning tree, i.e. some root UAV from which information
  /// reaches every UAV along edges j -> i with a_ij > 0 (for an undirected graph: connectivity).
  /// Returns the smallest root, or -1 when there is none. O(n + e): the vertex that finishes last
  /// in a depth-first search along j -> i lies in a source component of the condensation; it is a
  /// root iff a search from it reaches everyone, and then the roots are exactly the UAVs that
  /// reach it (a search along i -> j, i.e. the in-links).
  /// `undirected`: the caller knows a_ij = a_ji, and one search from UAV 0 decides.
  long spanning_tree_root(bool undirected = false) const {
    const std::size_t n = size();
    if (n == 0) return -1;
    // Out-links j -> i (the transpose of the rows).
    std::vector<std::size_t> out_start(n + 1, 0), out(links_.size());
    for (const Link<S>& l : links_) ++out_start[sender(l) + 1];
    for (std::size_t j = 0; j < n; ++j) out_start[j + 1] += out_start[j];
    {
      std::vector<std::size_t> fill(out_start.begin(), out_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        for (const Link<S>& l : links(i)) out[fill[sender(l)]++] = i;
    }
    const auto out_links = [&](std::size_t j, std::vector<std::size_t>& next) {
      for (std::size_t k = out_start[j]; k < out_start[j + 1]; ++k) next.push_back(out[k]);
    };
    const auto in_links = [&](std::size_t i, std::vector<std::size_t>& next) {
      for (const Link<S>& l : links(i)) next.push_back(sender(l));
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
  template <class Distance>
  static std::vector<Entry> entries_of(std::size_t n, const std::vector<GraphEdge<S>>& edges,
                                       bool undirected, Distance& distance) {
    std::vector<Entry> entries;
    entries.reserve(undirected ? 2 * edges.size() : edges.size());
    const auto link = [](std::size_t j, S w, S d) {
      Link<S> l;
      l.neighbour = static_cast<int>(j);
      l.weight = w;
      l.expected_distance = d;
      return l;
    };
    for (const GraphEdge<S>& e : edges) {
      if (e.i >= n || e.j >= n || e.i == e.j) continue;
      const S d = e.expected_distance ? *e.expected_distance : distance(e.i, e.j);
      entries.emplace_back(e.i, link(e.j, e.weight, d));
      if (undirected)
        entries.emplace_back(
            e.j, link(e.i, e.weight, e.expected_distance ? d : distance(e.j, e.i)));
    }
    return entries;
  }

  std::vector<std::size_t> start_;  ///< row i: links_[start_[i] .. start_[i + 1])
  std::vector<Link<S>> links_;
};

/// The edges of a dense adjacency matrix (an input form, e.g. the YAML graph.adjacency): every
/// a_ij > 0 with i != j as a directed edge (i, j, a_ij), row by row, so that
/// SparseGraph(n, edges) (undirected = false) holds exactly the matrix's entries; a symmetric
/// matrix gives both directions of each link. `d`: the expected distances d_uij, n x n, or
/// nullptr (then the edges have none: ||x'_i - x'_j|| from the offsets); a `d` of another size
/// counts as nullptr. O(n^2). Check the matrix first with validate_adjacency().
template <class S>
std::vector<GraphEdge<S>> edges_from_adjacency(
    const MatrixX<S>& a, const typename detail::Identity<MatrixX<S>>::type* d = nullptr) {
  const std::size_t n = static_cast<std::size_t>(a.rows() < a.cols() ? a.rows() : a.cols());
  const bool matrix = d != nullptr && d->rows() == a.rows() && d->cols() == a.cols();
  std::vector<GraphEdge<S>> edges;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
      const S w = a(ii, jj);
      if (i == j || !(w > S(0))) continue;
      GraphEdge<S> e;
      e.i = i;
      e.j = j;
      e.weight = w;
      if (matrix) e.expected_distance = (*d)(ii, jj);
      edges.push_back(e);
    }
  return edges;
}

/// Every problem with a dense adjacency matrix, each with the entry as a path suffix ("[1][2]"):
/// not square, negative or non-finite weights, non-zero diagonal, asymmetric when `undirected`,
/// no spanning tree (assumption 3; path suffix empty). O(n^2), strings only for problems. A set-up
/// helper for loaders of the dense form (see edges_from_adjacency()).
template <class S>
ConfigIssues validate_adjacency(const MatrixX<S>& a, bool undirected) {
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
  if (errors.empty() &&
      !(n > 0 && SparseGraph<S>(n, edges_from_adjacency(a)).has_spanning_tree(undirected)))
    errors.push_back({"",
                      "the graph has no spanning tree (assumption 3): some UAV receives "
                      "no information from the others"});
  return errors;
}

}  // namespace iapf
