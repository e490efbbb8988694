// Parameters of the idealized ship (technical note §3) and the general matrix form.
#include "shipstab/vessel.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <numbers>

#include "test_util.h"

namespace shipstab {
namespace {

constexpr double kPi = std::numbers::pi;

// §3.1–3.2 at L = 100 m, written out by hand from the note:
//   B = L/10 = 10 m, D = L/20 = 5 m, m = L B D 1e3 = 5e6 kg, l_r = L/4 = 25 m,
//   a11 = 0.05 m, a22 = 0.3 m, a33 = a22 l_r², M_rb = diag(m, m, m l_r²),
//   d11q = ½ B D Cdx 1e3, d22q = ½ L D Cdy 1e3, d33q = Cdy D L⁴/64 1e3       (10)–(11)
//   d11 = d11q u0, d22 = d22q v0, d33 = d33q r0, u0 = 6, v0 = 2, r0 = π/90   (12)
TEST(IdealizedShip, ParametersMatchTheNoteAtL100) {
  const Vessel vessel;
  const double L = 100.0, B = 10.0, D = 5.0, m = 5e6, lr = 25.0;
  EXPECT_DOUBLE_EQ(vessel.mass(), L * B * D * 1e3);
  EXPECT_DOUBLE_EQ(vessel.mass(), 5e6);
  const Mat3& M_rb = vessel.rigid_body_mass();
  EXPECT_DOUBLE_EQ(M_rb(0, 0), m);
  EXPECT_DOUBLE_EQ(M_rb(1, 1), m);
  EXPECT_DOUBLE_EQ(M_rb(2, 2), m * lr * lr);
  EXPECT_DOUBLE_EQ(M_rb(1, 2), 0.0);
  const Mat3& M_a = vessel.added_mass();
  EXPECT_DOUBLE_EQ(M_a(0, 0), 0.05 * m);
  EXPECT_DOUBLE_EQ(M_a(1, 1), 0.3 * m);
  EXPECT_DOUBLE_EQ(M_a(2, 2), 0.3 * m * lr * lr);
  EXPECT_TRUE((M_a - Mat3(M_a.diagonal().asDiagonal())).isZero(0.0));
  const Vec3& dq = vessel.quadratic_damping();
  EXPECT_DOUBLE_EQ(dq(0), 0.5 * B * D * 0.5 * 1e3);
  EXPECT_DOUBLE_EQ(dq(1), 0.5 * L * D * 1.0 * 1e3);
  EXPECT_DOUBLE_EQ(dq(2), 1.0 * D * L * L * L * L / 64.0 * 1e3);
  const Mat3& Dl = vessel.linear_damping();
  EXPECT_DOUBLE_EQ(Dl(0, 0), dq(0) * 6.0);
  EXPECT_DOUBLE_EQ(Dl(1, 1), 5e5);  // d22 = ½·100·5·1·1e3·2
  EXPECT_DOUBLE_EQ(Dl(2, 2), 1.0 * D * std::pow(L, 4) / 64.0 * 1e3 * kPi / 90.0);
  EXPECT_TRUE((Dl - Mat3(Dl.diagonal().asDiagonal())).isZero(0.0));
  EXPECT_TRUE(vessel.cubic_damping().isZero(0.0));
  EXPECT_EQ(vessel.drag_law(), DragLaw::kComponentwise);
}

TEST(IdealizedShip, ScalesWithLength) {
  // m ∝ L³ (B, D ∝ L), I_z ∝ L⁵, d22q ∝ L², d33q ∝ L⁵.
  const Vessel a(samples::idealized_ship(100.0)), b(samples::idealized_ship(200.0));
  EXPECT_NEAR(b.mass() / a.mass(), 8.0, 1e-12);
  EXPECT_NEAR(b.rigid_body_mass()(2, 2) / a.rigid_body_mass()(2, 2), 32.0, 1e-12);
  EXPECT_NEAR(b.quadratic_damping()(1) / a.quadratic_damping()(1), 4.0, 1e-12);
  EXPECT_NEAR(b.quadratic_damping()(2) / a.quadratic_damping()(2), 32.0, 1e-12);
}

TEST(IdealizedShip, A33FollowsA22UnlessSet) {
  VesselSpec spec = samples::idealized_ship();
  set_parameter(spec, "added_mass.a22_ratio", 0.4);
  EXPECT_DOUBLE_EQ(Vessel(spec).added_mass()(2, 2), 0.4 * 5e6 * 625.0);
  EXPECT_DOUBLE_EQ(get_parameter(spec, "added_mass.a33_ratio"), 0.4);
  set_parameter(spec, "added_mass.a33_ratio", 0.1);
  EXPECT_DOUBLE_EQ(Vessel(spec).added_mass()(2, 2), 0.1 * 5e6 * 625.0);
}

TEST(GeneralVessel, IdealizedInGeneralFormIsTheSameVessel) {
  const VesselSpec ideal = samples::idealized_ship(137.0);
  VesselSpec general;
  general.inputs = to_general(ideal);
  const Vessel a(ideal), b(general);
  EXPECT_TRUE(a.mass_matrix().isApprox(b.mass_matrix(), 1e-15));
  EXPECT_TRUE(a.linear_damping().isApprox(b.linear_damping(), 1e-15));
  EXPECT_TRUE(a.quadratic_damping().isApprox(b.quadratic_damping(), 1e-15));
}

TEST(GeneralVessel, CoupledSampleHasXgTermsAndIsPositiveDefinite) {
  const Vessel v(samples::coupled_ship());
  const auto& g = std::get<GeneralVesselInputs>(v.spec().inputs);
  EXPECT_DOUBLE_EQ(v.rigid_body_mass()(1, 2), g.mass * g.xg);
  EXPECT_DOUBLE_EQ(v.rigid_body_mass()(2, 1), g.mass * g.xg);
  EXPECT_DOUBLE_EQ(v.added_mass()(1, 2), g.a23);
  EXPECT_TRUE(v.mass_matrix().isApprox(v.mass_matrix().transpose(), 0.0));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3>(v.mass_matrix()).eigenvalues().minCoeff(), 0.0);
  EXPECT_TRUE((v.mass_matrix() * v.mass_matrix_inverse()).isApprox(Mat3::Identity(), 1e-12));
}

TEST(Registry, GetSetEveryKeyBothForms) {
  for (VesselSpec spec : {samples::idealized_ship(), samples::coupled_ship()}) {
    for (const auto& key : parameter_names(spec)) {
      const double v = 0.5 + static_cast<double>(key.size());
      set_parameter(spec, key, v);
      EXPECT_DOUBLE_EQ(get_parameter(spec, key), v) << key;
    }
  }
}

TEST(Registry, UnknownKeyNamesItAndListsValidKeys) {
  VesselSpec spec = samples::idealized_ship();
  try {
    set_parameter(spec, "lenght", 3.0);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'lenght'"), std::string::npos) << what;
    EXPECT_NE(what.find("added_mass.a22_ratio"), std::string::npos) << what;
  }
}

TEST(Registry, ApplyOverrideParsesAndRejects) {
  VesselSpec spec = samples::idealized_ship();
  apply_override(spec, "length=200");
  apply_override(spec, "added_mass.a22_ratio=0.35");
  apply_override(spec, "drag_law=isotropic");
  EXPECT_DOUBLE_EQ(get_parameter(spec, "length"), 200.0);
  EXPECT_DOUBLE_EQ(get_parameter(spec, "added_mass.a22_ratio"), 0.35);
  EXPECT_EQ(spec.drag_law, DragLaw::kIsotropic);
  for (const char* bad : {"length", "=3", "length=abc", "length=1e999", "length=nan", "length=3x",
                          "nope=1", "drag_law=linear", "length="}) {
    VesselSpec s = samples::idealized_ship();
    try {
      apply_override(s, bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InvalidInput& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(std::string("--set '") + bad + "'", 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST(Validation, RejectsNonPhysicalVessels) {
  auto expect_invalid = [](VesselSpec spec, const std::string& key_in_message) {
    try {
      Vessel v(std::move(spec));
      ADD_FAILURE() << "accepted a vessel that should fail on " << key_in_message;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(key_in_message), std::string::npos) << e.what();
    }
  };
  auto ideal = [](const char* key, double v) {
    VesselSpec s = samples::idealized_ship();
    set_parameter(s, key, v);
    return s;
  };
  expect_invalid(ideal("length", 0.0), "length");
  expect_invalid(ideal("length", -5.0), "length");
  expect_invalid(ideal("length", std::numeric_limits<double>::quiet_NaN()), "length");
  expect_invalid(ideal("density", 0.0), "density");
  expect_invalid(ideal("added_mass.a22_ratio", -0.1), "a22_ratio");
  expect_invalid(ideal("damping.cdy", -1.0), "cdy");
  auto general = [](const char* key, double v) {
    VesselSpec s = samples::coupled_ship();
    set_parameter(s, key, v);
    return s;
  };
  expect_invalid(general("rigid_body.mass", 0.0), "rigid_body.mass");
  expect_invalid(general("rigid_body.iz", -1.0), "rigid_body.iz");
  expect_invalid(general("rigid_body.iz", 1.0), "rigid_body.iz");  // < m x_g²
  expect_invalid(general("added_mass.a23", 1e12), "M_A");          // not PSD
  expect_invalid(general("damping.d22", -1.0), "damping.d22");
  expect_invalid(general("damping.d33q", std::numeric_limits<double>::infinity()), "d33q");
}

}  // namespace
}  // namespace shipstab
