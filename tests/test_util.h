// Shared helpers for shipstab tests: seeded random states and vessels (seed printed).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "shipstab/vessel.h"

namespace shipstab::test {

/// A deterministic generator; the seed is printed so a failure can be reproduced.
inline std::mt19937_64 seeded_rng(std::uint64_t seed) {
  std::cout << "[ seed     ] " << seed << '\n';
  return std::mt19937_64(seed);
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Vec3 random_vec3(std::mt19937_64& rng, const Vec3& scale) {
  return Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).cwiseProduct(scale);
}

/// A random but physical general vessel around the idealized ship's magnitudes: x_g ≠ 0, coupled
/// symmetric positive definite M_A, coupled damping, both quadratic and cubic drag.
inline VesselSpec random_general_vessel(std::mt19937_64& rng) {
  GeneralVesselInputs g = to_general(samples::idealized_ship(uniform(rng, 20.0, 200.0)));
  const double m = g.mass;
  const double l = std::sqrt(g.iz / m);
  g.xg = uniform(rng, -0.1, 0.1) * l;
  g.iz += m * g.xg * g.xg;
  g.a11 *= uniform(rng, 0.5, 2.0);
  g.a22 *= uniform(rng, 0.5, 2.0);
  g.a33 *= uniform(rng, 0.5, 2.0);
  // |a_ij| <= 0.3 sqrt(a_ii a_jj) keeps M_A diagonally dominant, hence positive definite.
  g.a12 = uniform(rng, -0.3, 0.3) * std::sqrt(g.a11 * g.a22);
  g.a13 = uniform(rng, -0.3, 0.3) * std::sqrt(g.a11 * g.a33);
  g.a23 = uniform(rng, -0.3, 0.3) * std::sqrt(g.a22 * g.a33);
  g.d23 = uniform(rng, -0.3, 0.3) * std::sqrt(g.d22 * g.d33);
  g.d32 = uniform(rng, -0.3, 0.3) * std::sqrt(g.d22 * g.d33);
  g.d11c = uniform(rng, 0.0, 1.0) * g.d11q;
  g.d22c = uniform(rng, 0.0, 1.0) * g.d22q;
  g.d33c = uniform(rng, 0.0, 1.0) * g.d33q;
  VesselSpec spec;
  spec.name = "random general vessel";
  spec.drag_law = uniform(rng, 0, 1) < 0.5 ? DragLaw::kComponentwise : DragLaw::kIsotropic;
  spec.inputs = g;
  return spec;
}

}  // namespace shipstab::test
