// The idealized ship's hull force of eq. (9) written once for the test-only models that add a
// rudder or a propeller to it (tests/rudder_ship.h, tests/analysis/rudder_ship.h), templated on
// the scalar so that ModelBase differentiates it:
//   τ_hull = −D_l ν_r − diag(d_q |ν_r|) ν_r − C_RB(ν) ν − C_A(ν_r) ν_r,
// with C(x) x = (−r h_2, r h_1, u h_2 − v h_1), h = M x (x_g = 0, componentwise drag).
// `abs_of` is the |x| to use (guarded_abs, or a one-sided one).
#pragma once

#include <Eigen/Core>

#include "shipstab/vessel.h"

namespace shipstab::test {

template <class T, class Abs>
Eigen::Matrix<T, 3, 1> hull_force(const Vessel& hull, const Eigen::Matrix<T, 3, 1>& nu,
                                  const Eigen::Matrix<T, 3, 1>& nu_r, Abs abs_of) {
  using V3 = Eigen::Matrix<T, 3, 1>;
  auto coriolis = [](const Mat3& m, const V3& x) {
    const V3 h = m.cast<T>() * x;
    return V3(-x(2) * h(1), x(2) * h(0), x(0) * h(1) - x(1) * h(0));
  };
  const Vec3& q = hull.quadratic_damping();
  V3 damping = hull.linear_damping().cast<T>() * nu_r;
  for (int i = 0; i < 3; ++i) damping(i) += q(i) * abs_of(nu_r(i)) * nu_r(i);
  return -damping - coriolis(hull.rigid_body_mass(), nu) - coriolis(hull.added_mass(), nu_r);
}

}  // namespace shipstab::test
