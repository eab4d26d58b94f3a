// Tests include/iapf/consensus.hpp.
// The improved consensus protocol Eq. 25-26, checked against the paper's matrix form (Eq. 33, with
// the Laplacian L = D - A of Eq. 34 computed here from the dense matrix: the core has no graph
// type; sim/graph.hpp's SparseGraph::laplacian() is tested in tests/sim/test_graph.cpp) and its
// stability claim (Eq. 38-39) on the pure consensus system.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "iapf/consensus.hpp"
#include "support/diamond_adjacency.hpp"

using namespace iapf;
using iapf_test::diamond_adjacency;

namespace {

template <class S>
using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

/// L = D - A (Eq. 34), D the in-degree matrix: d_ii = sum_j a_ij (§2.3).
MatrixX<double> laplacian(const MatrixX<double>& a) {
  return MatrixX<double>(a.rowwise().sum().asDiagonal()) - a;
}

}  // namespace

TEST_CASE("summing Eq. 25 over neighbours equals the matrix form -g1 L x_hat - g2 L v_hat (Eq. 33)",
          "[consensus]") {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 10);
  const MatrixX<double> A = diamond_adjacency();
  const MatrixX<double> L = laplacian(A);
  ConsensusGains<double> g;
  std::vector<FormationError<double>> e(4);
  MatrixX<double> X(4, 3), Vv(4, 3);
  for (int i = 0; i < 4; ++i) {
    e[i].position = Vec3<double>(n(rng), n(rng), n(rng));
    e[i].velocity = Vec3<double>(n(rng), n(rng), n(rng));
    X.row(i) = e[i].position.transpose();
    Vv.row(i) = e[i].velocity.transpose();
  }
  const MatrixX<double> matrix_form = -g.gamma1 * L * X - g.gamma2 * L * Vv;
  for (int i = 0; i < 4; ++i) {
    Vec3<double> u = Vec3<double>::Zero();
    for (int j = 0; j < 4; ++j) u += consensus_term(e[i], e[j], A(i, j), g);
    CHECK((u - matrix_form.row(i).transpose()).norm() < 1e-12 * (1 + u.norm()));
  }
}

TEST_CASE(
    "without potential fields Eq. 25 reaches consensus (Eq. 30) and V(t) of Eq. 38 never rises",
    "[consensus]") {
  // Closed loop x_hat' = v_hat, v_hat' = u_c (Eq. 29 with F_us = 0), integrated finely.
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 5);
  const MatrixX<double> A = diamond_adjacency();
  const MatrixX<double> L = laplacian(A);
  ConsensusGains<double> g;
  g.gamma1 = 0.05;  // faster than §5.1's 0.001 so that the test converges in a short horizon
  std::vector<FormationError<double>> e(4);
  for (auto& s : e) {
    s.position = Vec3<double>(n(rng), n(rng), n(rng));
    s.velocity = Vec3<double>(n(rng), n(rng), n(rng));
  }
  const auto energy = [&] {  // Eq. 38 with U = 0
    MatrixX<double> X(4, 3), Vv(4, 3);
    for (int i = 0; i < 4; ++i) {
      X.row(i) = e[i].position.transpose();
      Vv.row(i) = e[i].velocity.transpose();
    }
    return 0.5 * (Vv.transpose() * Vv).trace() + 0.5 * g.gamma1 * (X.transpose() * L * X).trace();
  };
  const auto spread = [&] {
    double worst = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        worst = std::max({worst, (e[i].position - e[j].position).norm(),
                          (e[i].velocity - e[j].velocity).norm()});
    return worst;
  };
  const double dt = 1e-3;
  const double spread0 = spread();
  double v_prev = energy();
  // Eq. 38 counts the kinetic energy of the common mode too; with the centre of mass moving at a
  // constant velocity, V converges to that constant instead of 0, and it never increases. The
  // explicit integration adds O(dt^2) per step; allow that much.
  double worst_rise = 0;
  for (int k = 0; k < 200000; ++k) {
    std::vector<Vec3<double>> u(4, Vec3<double>::Zero());
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) u[i] += consensus_term(e[i], e[j], A(i, j), g);
    for (int i = 0; i < 4; ++i) {
      e[i].velocity += dt * u[i];
      e[i].position += dt * e[i].velocity;
    }
    const double v = energy();
    worst_rise = std::max(worst_rise, v - v_prev);
    v_prev = v;
  }
  CHECK(worst_rise < 1e-6 * v_prev + 1e-9);
  CHECK(spread() < 1e-3 * spread0);
}
