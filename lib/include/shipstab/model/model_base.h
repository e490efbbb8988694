// ModelBase<Derived, NI>: the force Jacobians of every model written once, by forward-mode
// automatic differentiation (Eigen's AutoDiffScalar, unsupported/Eigen/AutoDiff) over the
// scalar-templated force of the model,
//
//   template <class T> Eigen::Matrix<T, 3, 1> Derived::force_t(const Eigen::Matrix<T, 3, 1>& nu,
//       const Eigen::Matrix<T, 3, 1>& nu_r, const Eigen::Matrix<T, NI, 1>& input, int side) const;
//
// with NI the number of inputs (the model's own plus the three external force components). The
// derivative vectors have the fixed size 6 + NI, so nothing is allocated on the heap. `side`
// (+1/−1) picks the branch where the force switches at the point itself (see Model).
//
// Include this header only in the .cpp of a model (AutoDiff is a heavy include).
#pragma once

#include <Eigen/Core>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>

#include "shipstab/model/model.h"

namespace shipstab {

/// √(a² + b²) with a derivative that is 0 (not NaN) at a = b = 0: every use here multiplies it
/// by a component that vanishes there too, so the product's derivative is exactly 0.
template <class T>
T guarded_hypot(const T& a, const T& b) {
  using std::sqrt;
  const T s = a * a + b * b;
  if (s == T(0.0)) return T(0.0) * a;  // value 0, derivative 0
  return sqrt(s);
}

/// |x| whose derivative at 0 is 0 (Eigen's abs gives sign(0) = 0 as well; stated here).
template <class T>
T guarded_abs(const T& x) {
  using std::abs;
  return abs(x);
}

/// ∂τ/∂(ν, ν_r, input) of a generic force functor f(nu, nu_r, input, side) — a lambda with
/// `auto` parameters that computes τ for any scalar type — by forward-mode AutoDiff.
template <int NI, class Force>
ForceJacobians autodiff_force_jacobians(const Force& f, const Vec3& nu, const Vec3& nu_r,
                                        const InputVec& input, int side) {
  constexpr int kDerivatives = 6 + NI;
  using Derivative = Eigen::Matrix<double, kDerivatives, 1>;
  using AD = Eigen::AutoDiffScalar<Derivative>;
  Eigen::Matrix<AD, 3, 1> nu_ad, nu_r_ad;
  Eigen::Matrix<AD, NI, 1> in_ad;
  for (int i = 0; i < 3; ++i) {
    nu_ad(i) = AD(nu(i), kDerivatives, i);
    nu_r_ad(i) = AD(nu_r(i), kDerivatives, 3 + i);
  }
  for (int i = 0; i < NI; ++i) in_ad(i) = AD(input(i), kDerivatives, 6 + i);
  const Eigen::Matrix<AD, 3, 1> tau = f(nu_ad, nu_r_ad, in_ad, side);
  ForceJacobians j;
  j.d_input.resize(3, NI);
  for (int row = 0; row < 3; ++row) {
    const Derivative& d = tau(row).derivatives();
    for (int c = 0; c < 3; ++c) {
      j.d_nu(row, c) = d(c);
      j.d_nu_r(row, c) = d(3 + c);
    }
    for (int c = 0; c < NI; ++c) j.d_input(row, c) = d(6 + c);
  }
  return j;
}

/// CRTP base: force() and force_jacobians() from Derived::force_t (see the top of this file).
template <class Derived, int NI>
class ModelBase : public Model {
 public:
  static constexpr int kInputs = NI;

  Vec3 force(const Vec3& nu, const Vec3& nu_r, const InputVec& input) const override {
    const Eigen::Matrix<double, NI, 1> in = input.template head<NI>();
    return derived().template force_t<double>(nu, nu_r, in, +1);
  }

  ForceJacobians force_jacobians(const Vec3& nu, const Vec3& nu_r, const InputVec& input,
                                 int side = +1) const override {
    return autodiff_force_jacobians<NI>(
        [this](const auto& a, const auto& b, const auto& c, int s) {
          using T = typename std::decay_t<decltype(a)>::Scalar;
          return derived().template force_t<T>(a, b, c, s);
        },
        nu, nu_r, input, side);
  }

 protected:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

}  // namespace shipstab
