// The model interface on the matrix vessel: the generic (*) of model.h equals eq. (9) of
// kinetics.h, the AutoDiff Jacobians equal the hand-derived ones, the parameter table drives
// get/with, and the registry loads every shipped matrix-vessel file.
#include "shipstab/model/model.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "numdiff.h"
#include "shipstab/kinetics.h"
#include "shipstab/model/registry.h"
#include "shipstab/vessel_io.h"
#include "test_util.h"

namespace shipstab {
namespace {

TEST(Model, VesselInputsAreTheGeneralizedForce) {
  const Vessel vessel;
  ASSERT_EQ(vessel.input_count(), 3);
  EXPECT_EQ(vessel.inputs()[0].name, "F_u");
  EXPECT_EQ(vessel.inputs()[2].unit, "N m");
  EXPECT_EQ(vessel.input_index("F_r", "test"), 2);
  EXPECT_FALSE(vessel.find_input("delta"));
  EXPECT_THROW(vessel.input_index("delta", "--input"), InvalidInput);
  EXPECT_EQ(vessel.form(), "idealized");
  EXPECT_DOUBLE_EQ(vessel.length(), 100.0);
}

// The generic acceleration M⁻¹(τ + K ν̇_c) of model.cpp, called on the vessel, equals the
// hand-written eq. (9) of kinetics.cpp (to rounding), with and without current.
TEST(Model, GenericAccelerationEqualsEquationNine) {
  auto rng = test::seeded_rng(20261215);
  for (int trial = 0; trial < 200; ++trial) {
    const Vessel vessel(trial % 2 ? test::random_general_vessel(rng) : samples::idealized_ship());
    const Vec3 nu = test::random_vec3(rng, Vec3(8.0, 2.0, 0.05));
    const Vec3 f = test::random_vec3(rng, Vec3(1e6, 1e6, 1e8));
    const Current current{test::uniform(rng, 0.0, 1.0), test::uniform(rng, -3.0, 3.0)};
    const double psi = test::uniform(rng, -3.0, 3.0);
    const Vec3 expected = acceleration(vessel, current, psi, nu, f);
    const Vec3 generic = vessel.Model::acceleration(current, psi, nu, vessel.input_with_force(f));
    EXPECT_LE((generic - expected).norm(), 1e-12 * (1.0 + expected.norm())) << trial;
    EXPECT_EQ(vessel.acceleration(current, psi, nu, vessel.input_with_force(f)), expected);
  }
}

// AutoDiff of the templated force = the hand-derived Jacobians = central differences.
TEST(Model, AutoDiffJacobianEqualsAnalyticAndCentralDifferences) {
  auto rng = test::seeded_rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    VesselSpec spec = trial % 3 ? test::random_general_vessel(rng) : samples::idealized_ship();
    if (trial % 4 == 1) spec.drag_law = DragLaw::kIsotropic;
    const Vessel vessel(spec);
    const Vec3 nu = test::random_vec3(rng, Vec3(8.0, 2.0, 0.05));
    const Vec3 nu_r = nu - test::random_vec3(rng, Vec3(1.0, 1.0, 0.0));
    const InputVec in = vessel.input_with_force(test::random_vec3(rng, Vec3(1e6, 1e6, 1e8)));
    const ForceJacobians a = vessel.force_jacobians(nu, nu_r, in);
    const ForceJacobians ad = vessel.autodiff_force_jacobians(nu, nu_r, in);
    const double scale = a.d_nu_r.cwiseAbs().maxCoeff() + a.d_nu.cwiseAbs().maxCoeff();
    EXPECT_LE((a.d_nu - ad.d_nu).cwiseAbs().maxCoeff(), 1e-13 * scale) << trial;
    EXPECT_LE((a.d_nu_r - ad.d_nu_r).cwiseAbs().maxCoeff(), 1e-13 * scale) << trial;
    EXPECT_EQ((a.d_input - ad.d_input).cwiseAbs().maxCoeff(), 0.0);
    const auto fd = test::central_difference_jacobian<3, 3>(
        [&](const Vec3& x) { return vessel.force(nu, x, in); }, nu_r, 1e-6, 1.0);
    EXPECT_LE(test::scaled_jacobian_error(ad.d_nu_r, fd, Vec3(8.0, 2.0, 0.05)), 1e-6) << trial;
  }
}

// At U_r = 0 the isotropic law's √ is guarded: finite derivatives, equal to the analytic ones.
TEST(Model, AutoDiffIsFiniteAtZeroRelativeSpeed) {
  VesselSpec spec = samples::idealized_ship();
  spec.drag_law = DragLaw::kIsotropic;
  const Vessel vessel(spec);
  const Vec3 zero = Vec3::Zero();
  const ForceJacobians ad = vessel.autodiff_force_jacobians(zero, zero, vessel.default_input());
  const ForceJacobians a = vessel.force_jacobians(zero, zero, vessel.default_input());
  ASSERT_TRUE(ad.d_nu_r.allFinite());
  EXPECT_EQ((ad.d_nu_r - a.d_nu_r).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Model, ParameterTableDrivesGetAndWith) {
  const Vessel vessel;
  const ParameterTable& table = vessel.parameters();
  EXPECT_EQ(table.at("a22").key, "added_mass.a22_ratio");
  EXPECT_EQ(table.at("L").key, "length");
  EXPECT_DOUBLE_EQ(vessel.get("a22"), 0.3);
  const auto longer = vessel.with("length", 200.0);
  EXPECT_DOUBLE_EQ(longer->length(), 200.0);
  EXPECT_DOUBLE_EQ(longer->mass_matrix()(0, 0), 200.0 * 20.0 * 10.0 * 1000.0 * 1.05);
  EXPECT_THROW((void)vessel.with("length", -1.0), InvalidInput);
  EXPECT_THROW((void)vessel.get("no_such_key"), InvalidInput);
  const auto [lo, hi] = table.tune_bounds(table.at("a22"), 0.3);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 2.0);
  const Vessel general(samples::coupled_ship());
  EXPECT_EQ(general.parameters().at("xg").key, "rigid_body.xg");
  EXPECT_DOUBLE_EQ(general.get("xg"), 5.0);
}

TEST(Model, RegistryLoadsEveryMatrixVesselFileBitForBit) {
  const std::filesystem::path dir = std::filesystem::path(SHIPSTAB_SOURCE_DIR) / "data/vessels";
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const auto model = load_model(entry.path());
    if (model->form() != "idealized" && model->form() != "general") continue;
    const auto again = parse_model(model->to_toml(), "round-trip");
    EXPECT_EQ(again->to_toml(), model->to_toml()) << entry.path();
    EXPECT_EQ(again->mass_matrix(), model->mass_matrix()) << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 4);
}

TEST(Model, OverrideThroughTheRegistryKeepsTheVesselMessages) {
  const Vessel vessel;
  const auto longer = apply_model_override(vessel, "length=200");
  EXPECT_DOUBLE_EQ(longer->length(), 200.0);
  try {
    (void)apply_model_override(vessel, "lenght=200");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("--set 'lenght=200'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shipstab
