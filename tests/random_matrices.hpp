// Seeded random test matrices (column-major fill, so a seed gives the same matrix everywhere).
#pragma once

#include <Eigen/Core>
#include <random>

namespace sliver::test {

// Entries drawn from the standard normal distribution.
inline Eigen::MatrixXd random_normal(std::mt19937& gen, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> d;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = d(gen);
  return m;
}

// Integer entries in [-k, k].
inline Eigen::MatrixXd random_integers(std::mt19937& gen, Eigen::Index rows, Eigen::Index cols, int k) {
  std::uniform_int_distribution<int> d(-k, k);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = d(gen);
  return m;
}

}  // namespace sliver::test
