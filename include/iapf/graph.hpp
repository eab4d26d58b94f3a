// Communication graph of §2.3: weighted adjacency A = [a_ij] (a_ij > 0 iff UAV i receives from
// UAV j, a_ii = 0), in-degree matrix D, Laplacian L = D - A (Eq. 34), neighbour sets N_i and the
// spanning-tree condition of assumption 3. Used at set-up; nothing here runs in a control step.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "iapf/validation.hpp"

namespace iapf {

template <class S>
using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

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
  /// connectivity. Returns the root, or -1 when there is none.
  long spanning_tree_root() const {
    const std::size_t n = size();
    for (std::size_t root = 0; root < n; ++root) {
      std::vector<char> seen(n, 0);
      std::vector<std::size_t> stack{root};
      seen[root] = 1;
      std::size_t count = 1;
      while (!stack.empty()) {
        const std::size_t j = stack.back();
        stack.pop_back();
        for (std::size_t i = 0; i < n; ++i)
          if (!seen[i] && a_(i, j) > S(0)) {
            seen[i] = 1;
            ++count;
            stack.push_back(i);
          }
      }
      if (count == n) return static_cast<long>(root);
    }
    return -1;
  }
  bool has_spanning_tree() const { return size() > 0 && spanning_tree_root() >= 0; }

  /// Every problem with the matrix, each with the entry as a path suffix ("[1][2]"): not square,
  /// negative or non-finite weights, non-zero diagonal, asymmetric when `undirected`, no spanning
  /// tree (path suffix empty).
  ConfigIssues validate(bool undirected) const {
    ConfigIssues errors;
    if (a_.rows() != a_.cols()) {
      errors.push_back({"", "must be square, got " + std::to_string(a_.rows()) + " x " +
                                std::to_string(a_.cols())});
      return errors;
    }
    const auto at = [](std::size_t i, std::size_t j) {
      return "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
    };
    for (std::size_t i = 0; i < size(); ++i)
      for (std::size_t j = 0; j < size(); ++j) {
        const S w = a_(i, j);
        const std::string v = detail::format_value(w);
        if (!std::isfinite(w) || w < S(0))
          errors.push_back({at(i, j), "weights must be finite and >= 0, got " + v});
        else if (i == j && w != S(0))
          errors.push_back({at(i, j), "the diagonal must be 0 (a_ii = 0), got " + v});
        else if (undirected && j > i && w != a_(j, i))
          errors.push_back({at(i, j), "an undirected graph needs a_ij = a_ji, got " + v + " and " +
                                          detail::format_value(a_(j, i)) + " at " + at(j, i)});
      }
    if (errors.empty() && !has_spanning_tree())
      errors.push_back({"",
                        "the graph has no spanning tree (assumption 3): some UAV receives "
                        "no information from the others"});
    return errors;
  }

 private:
  MatrixX<S> a_;
};

}  // namespace iapf
