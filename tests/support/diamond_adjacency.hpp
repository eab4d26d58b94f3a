// The diamond's adjacency matrix A of Eq. 42 (a_ij = 2 along the four sides of the diamond),
// shared by tests/test_consensus.cpp (core) and tests/sim/test_graph.cpp.
#pragma once

#include <Eigen/Core>

namespace iapf_test {

inline Eigen::MatrixXd diamond_adjacency() {  // Eq. 42
  Eigen::MatrixXd a(4, 4);
  a << 0, 2, 2, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 2, 2, 0;
  return a;
}

}  // namespace iapf_test
