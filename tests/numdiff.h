// The one shared central-difference Jacobian helper of the test suite (cf. Sophus
// sophus/num_diff.hpp, Pinocchio unittest/*-derivatives.cpp). Every analytic Jacobian in the
// project is checked against it.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace shipstab::test {

/// Central-difference Jacobian of f: R^n → R^m at x,
///   J(:, j) = (f(x + h_j e_j) − f(x − h_j e_j)) / (2 h_j),  h_j = rel_step · max(|x_j|,
///   abs_scale).
/// Truncation error O(h²) · |f'''|, round-off O(eps |f| / h): with the default rel_step 1e−6 the
/// result is good to about 1e−8 relative for smooth f (compare with a tolerance of ~1e−6).
/// `Func` is callable as `Eigen::Matrix<double, M, 1> f(const Eigen::Matrix<double, N, 1>&)`.
template <int M, int N, class Func>
Eigen::Matrix<double, M, N> central_difference_jacobian(Func&& f,
                                                        const Eigen::Matrix<double, N, 1>& x,
                                                        double rel_step = 1e-6,
                                                        double abs_scale = 1.0) {
  Eigen::Matrix<double, M, N> jac;
  for (int j = 0; j < N; ++j) {
    const double h = rel_step * std::max(std::abs(x(j)), abs_scale);
    Eigen::Matrix<double, N, 1> xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    jac.col(j) = (f(xp) - f(xm)) / (xp(j) - xm(j));  // exact representable step
  }
  return jac;
}

/// Unit-consistent error of an analytic Jacobian `a` against a reference `b` (same size):
/// each column j is scaled by the typical size x_scale(j) of input j (so J_ij x_scale_j is the
/// change of output i caused by a typical change of input j), and each row's error is taken
/// relative to that row's largest scaled entry (or `floor` for an all-zero row).
///   error = max_i max_j |a_ij − b_ij| s_j / max(max_k |b_ik| s_k, floor)
template <class A, class B, class S>
double scaled_jacobian_error(const A& a, const B& b, const S& x_scale, double floor = 1e-300) {
  double worst = 0.0;
  for (int i = 0; i < b.rows(); ++i) {
    double row_scale = floor;
    for (int k = 0; k < b.cols(); ++k)
      row_scale = std::max(row_scale, std::abs(b(i, k)) * x_scale(k));
    for (int j = 0; j < b.cols(); ++j)
      worst = std::max(worst, std::abs(a(i, j) - b(i, j)) * x_scale(j) / row_scale);
  }
  return worst;
}

}  // namespace shipstab::test
