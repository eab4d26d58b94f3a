// Tests include/iapf/sim/graph.hpp.
// Graph theory of §2.3: the Laplacian of Eq. 34, neighbour sets, assumption 3 (spanning tree) and
// the checks of a dense adjacency matrix. (The consensus protocol, Eq. 25-26 and 33:
// tests/test_consensus.cpp.)
#include <catch2/catch.hpp>
#include <random>

#include "iapf/sim/graph.hpp"
#include "support/diamond_adjacency.hpp"

using namespace iapf;
using iapf_test::diamond_adjacency;

namespace {
/// The graph of a dense matrix: its entries a_ij > 0, i != j.
SparseGraph<double> graph_of(const MatrixX<double>& a) {
  return SparseGraph<double>(static_cast<std::size_t>(a.rows()), edges_from_adjacency(a));
}
/// N_i: the UAVs j with a_ij > 0, i.e. those UAV i receives information from.
std::vector<std::size_t> neighbours(const SparseGraph<double>& g, std::size_t i) {
  std::vector<std::size_t> out;
  for (const Link<double>& l : g.links(i)) out.push_back(SparseGraph<double>::sender(l));
  return out;
}
}  // namespace

TEST_CASE("the diamond's Laplacian is L = D - A (Eq. 34) with in-degrees 4", "[graph]") {
  const SparseGraph<double> g = graph_of(diamond_adjacency());
  const MatrixX<double> L = g.laplacian();
  for (int i = 0; i < 4; ++i) {
    CHECK(L(i, i) == 4.0);
    CHECK(L.row(i).sum() == 0.0);  // rows of a Laplacian sum to zero
    for (int j = 0; j < 4; ++j)
      if (i != j) CHECK(L(i, j) == -diamond_adjacency()(i, j));
  }
  CHECK(neighbours(g, 0) == std::vector<std::size_t>{1, 2});
  CHECK(neighbours(g, 1) == std::vector<std::size_t>{0, 3});
  CHECK(g.is_symmetric());
  CHECK(g.has_spanning_tree());
  CHECK(validate_adjacency(diamond_adjacency(), true).empty());
}

TEST_CASE("assumption 3: a graph with a cut-off UAV has no spanning tree", "[graph]") {
  MatrixX<double> a = diamond_adjacency();
  a.row(3).setZero();
  a.col(3).setZero();
  CHECK_FALSE(graph_of(a).has_spanning_tree());
  const ConfigIssues issues = validate_adjacency(a, true);
  REQUIRE(issues.size() == 1);
  CHECK_THAT(issues[0].message, Catch::Contains("spanning tree"));
}

TEST_CASE("a directed chain 1 -> 2 -> 3 has a spanning tree rooted at UAV 1", "[graph]") {
  MatrixX<double> a = MatrixX<double>::Zero(3, 3);
  a(1, 0) = 1;  // UAV 2 receives from UAV 1
  a(2, 1) = 1;  // UAV 3 receives from UAV 2
  CHECK(graph_of(a).spanning_tree_root() == 0);
  CHECK(validate_adjacency(a, false).empty());
  CHECK_FALSE(validate_adjacency(a, true).empty());  // not symmetric
}

TEST_CASE("graph validation names each bad entry", "[graph]") {
  MatrixX<double> a = diamond_adjacency();
  a(0, 0) = 1;
  a(1, 3) = -2;
  a(2, 3) = 5;
  const ConfigIssues issues = validate_adjacency(a, true);
  std::vector<std::string> paths;
  for (const auto& i : issues) paths.push_back(i.path);
  CHECK(std::find(paths.begin(), paths.end(), "[0][0]") != paths.end());
  CHECK(std::find(paths.begin(), paths.end(), "[1][3]") != paths.end());
  CHECK(std::find(paths.begin(), paths.end(), "[2][3]") != paths.end());
}

namespace {

/// Assumption 3 by brute force: a search from every candidate root (O(n^3) on the matrix).
long brute_force_root(const MatrixX<double>& a) {
  const auto n = static_cast<std::size_t>(a.rows());
  for (std::size_t root = 0; root < n; ++root) {
    std::vector<char> seen(n, 0);
    std::vector<std::size_t> stack{root};
    seen[root] = 1;
    std::size_t count = 1;
    while (!stack.empty()) {
      const std::size_t j = stack.back();
      stack.pop_back();
      for (std::size_t i = 0; i < n; ++i)
        if (!seen[i] && a(Eigen::Index(i), Eigen::Index(j)) > 0) {
          seen[i] = 1;
          ++count;
          stack.push_back(i);
        }
    }
    if (count == n) return static_cast<long>(root);
  }
  return -1;
}

}  // namespace

TEST_CASE("SparseGraph holds the rows of A in ascending j and finds the same spanning-tree root",
          "[graph]") {
  std::mt19937 rng(7);
  int with_tree = 0, without = 0, late_root = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto n = static_cast<Eigen::Index>(1 + trial % 23);
    const bool undirected = trial % 4 == 0;
    // Sparse random graphs near the threshold, so that both answers are common.
    const double p = (0.6 + 0.2 * (trial % 5)) / double(n);
    std::uniform_real_distribution<double> u(0, 1);
    MatrixX<double> a = MatrixX<double>::Zero(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        if (i != j && u(rng) < p) {
          a(i, j) = 1 + double((i * 7 + j) % 5);
          if (undirected) a(j, i) = a(i, j);
        }
    if (trial % 7 == 3 && n > 2) a(1, 1) = 3;  // the diagonal is no link
    const SparseGraph<double> g = graph_of(a);
    REQUIRE(g.size() == std::size_t(n));
    std::size_t entries = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const auto row = g.links(i);
      for (std::size_t k = 0; k < row.size(); ++k) {
        const std::size_t j = SparseGraph<double>::sender(row[k]);
        REQUIRE(j != i);
        REQUIRE(a(Eigen::Index(i), Eigen::Index(j)) == row[k].weight);
        if (k > 0) REQUIRE(row[k].neighbour > row[k - 1].neighbour);
        ++entries;
      }
      for (std::size_t j = 0; j < g.size(); ++j) {
        const double w = i == j ? 0.0 : a(Eigen::Index(i), Eigen::Index(j));
        REQUIRE(g.weight(i, j) == w);
        REQUIRE(g.linked(i, j) == (i != j && (w > 0 || a(Eigen::Index(j), Eigen::Index(i)) > 0)));
      }
    }
    REQUIRE(entries == g.entry_count());
    const long want = brute_force_root(a);
    INFO("trial " << trial << ", n " << n);
    CHECK(g.spanning_tree_root() == want);
    // The same entries given as (receiver, Link) pairs, diagonal included (left out).
    std::vector<SparseGraph<double>::Entry> pairs;
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        if (a(i, j) > 0) pairs.push_back({std::size_t(i), {int(j), a(i, j), 1.0}});
    CHECK(SparseGraph<double>(std::size_t(n), pairs).spanning_tree_root() == want);
    if (undirected) CHECK(g.has_spanning_tree(true) == (want >= 0));
    bool symmetric = true;
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) symmetric = symmetric && (i == j || a(i, j) == a(j, i));
    CHECK(g.is_symmetric() == symmetric);
    (want >= 0 ? with_tree : without) += 1;
    late_root += want > 0 ? 1 : 0;
  }
  CHECK(with_tree > 50);
  CHECK(without > 50);
  CHECK(late_root > 10);  // roots other than UAV 0 were found as well
}

TEST_CASE("SparseGraph finds a spanning tree of a 100 000-UAV directed ring in linear time",
          "[graph]") {
  const std::size_t n = 100000;
  std::vector<GraphEdge<double>> e;
  for (std::size_t i = 0; i + 1 < n; ++i) e.push_back({i + 1, i, 1.0, 1.0});  // i -> i + 1
  SparseGraph<double> chain(n, e);
  CHECK(chain.spanning_tree_root() == 0);  // quadratic root search would take minutes
  e.push_back({0, n - 1, 1.0, 1.0});       // closed: every UAV is a root, the smallest is 0
  CHECK(SparseGraph<double>(n, e).spanning_tree_root() == 0);
  e.erase(e.begin() + 500);  // 500 -> 501 cut: the chain from 501 round to 500 remains
  CHECK(SparseGraph<double>(n, e).spanning_tree_root() == 501);
  e.erase(e.begin() + 7000);  // a second cut: no root
  CHECK(SparseGraph<double>(n, e).spanning_tree_root() == -1);
}
