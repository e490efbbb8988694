// Vessel and scenario files (lib/src/vessel_io.cpp): the shipped data files, closed forms of the
// note's ship loaded from its file, exact round trips, defaults, error lines, atomic saving.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "shipstab/model/registry.h"
#include "shipstab/simulation.h"
#include "shipstab/vessel_io.h"

namespace shipstab {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(SHIPSTAB_SOURCE_DIR);
const fs::path kVessels = kSource / "data" / "vessels";
const fs::path kScenarios = kSource / "data" / "scenarios";

/// Field-by-field equality of two specs: strings, drag law, form, every registry key bit for bit
/// (so -0.0 differs from 0.0) and whether the optional a33_ratio is set.
void expect_same_spec(const VesselSpec& a, const VesselSpec& b, bool compare_text = true) {
  if (compare_text) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.source, b.source);
  }
  EXPECT_EQ(a.drag_law, b.drag_law);
  ASSERT_EQ(a.is_idealized(), b.is_idealized());
  for (const auto& key : parameter_names(a)) {
    const double va = get_parameter(a, key);
    const double vb = get_parameter(b, key);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(va), std::bit_cast<std::uint64_t>(vb))
        << key << ": " << va << " vs " << vb;
  }
  if (a.is_idealized()) {
    const auto& ia = std::get<IdealizedShipInputs>(a.inputs);
    const auto& ib = std::get<IdealizedShipInputs>(b.inputs);
    EXPECT_EQ(ia.a33_ratio.has_value(), ib.a33_ratio.has_value());
  }
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "<no InvalidInput thrown>";
}

fs::path make_temp_dir(const std::string& tag) {
  const fs::path dir =
      fs::temp_directory_path() / ("shipstab_vessel_io_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// ─── closed forms of the note's ship, loaded from its file ───────────────────────────────────

TEST(VesselFile, NoteShipFromFileGivesTheClosedFormsOfSection3) {
  const Vessel vessel(load_vessel(kVessels / "idealized_ship.toml"));
  // Note §3.1 at L = 100 m: B = L/10 = 10 m, D = L/20 = 5 m, m = L B D 1e3 = 5e6 kg,
  // l_r = L/4 = 25 m, a11 = 0.05 m, a22 = 0.3 m, a33 = a22 l_r², M_RB = diag(m, m, m l_r²).
  const double L = 100.0, B = L / 10.0, D = L / 20.0, rho = 1e3;
  const double m = L * B * D * rho, lr = L / 4.0;
  EXPECT_DOUBLE_EQ(m, 5e6);
  const double a11 = 0.05 * m, a22 = 0.3 * m, a33 = a22 * lr * lr;
  // Eq. (10): d11q = ½ B D C_dx 1e3, d22q = ½ L D C_dy 1e3; eq. (11): d33q = C_dy D L⁴/64 1e3;
  // eq. (12): d11 = d11q u0, d22 = d22q v0, d33 = d33q r0 with u0 = 6, v0 = 2, r0 = π/90.
  const double cdx = 0.5, cdy = 1.0;
  const double d11q = 0.5 * B * D * cdx * rho, d22q = 0.5 * L * D * cdy * rho;
  const double d33q = cdy * D * std::pow(L, 4) / 64.0 * rho;
  const double d11 = d11q * 6.0, d22 = d22q * 2.0, d33 = d33q * std::numbers::pi / 90.0;

  EXPECT_DOUBLE_EQ(vessel.mass(), 5e6);
  const Mat3& M = vessel.mass_matrix();
  EXPECT_NEAR(M(0, 0), m + a11, 1e-9 * m);
  EXPECT_NEAR(M(1, 1), m + a22, 1e-9 * m);
  EXPECT_NEAR(M(2, 2), m * lr * lr + a33, 1e-9 * m * lr * lr);
  const Mat3& Dl = vessel.linear_damping();
  EXPECT_NEAR(Dl(0, 0), d11, 1e-12 * d11);
  EXPECT_NEAR(Dl(1, 1), d22, 1e-12 * d22);
  EXPECT_NEAR(Dl(2, 2), d33, 1e-12 * d33);
  EXPECT_NEAR(vessel.quadratic_damping()(0), d11q, 1e-12 * d11q);
  EXPECT_NEAR(vessel.quadratic_damping()(1), d22q, 1e-12 * d22q);
  EXPECT_NEAR(vessel.quadratic_damping()(2), d33q, 1e-12 * d33q);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_EQ(M(i, j), 0.0) << i << "," << j;
        EXPECT_EQ(Dl(i, j), 0.0) << i << "," << j;
      }
  // Eq. (24): u_crit = sqrt(d22 d33 / (m11 (a22 − a11))) = 4.56 m/s in the note (2 decimals).
  const double u_crit = std::sqrt(Dl(1, 1) * Dl(2, 2) / (M(0, 0) * (a22 - a11)));
  EXPECT_NEAR(u_crit, 4.56, 0.005);
}

TEST(VesselFile, LongShipFileScalesAsTheNoteSays) {
  const Vessel v(load_vessel(kVessels / "idealized_ship_200m.toml"));
  // m = L B D ρ = L³/200 · 1e3 → 4e7 kg at L = 200; d33q ∝ D L⁴ ∝ L⁵ → 32 × 7.8125e9.
  EXPECT_DOUBLE_EQ(v.mass(), 200.0 * 20.0 * 10.0 * 1e3);
  EXPECT_NEAR(v.quadratic_damping()(2), 32.0 * 7.8125e9, 1e-6);
}

// ─── shipped files equal the named samples ──────────────────────────────────────────────────

TEST(VesselFile, ShippedFilesEqualTheSamples) {
  expect_same_spec(load_vessel(kVessels / "idealized_ship.toml"), samples::idealized_ship());
  expect_same_spec(load_vessel(kVessels / "coupled_ship.toml"), samples::coupled_ship());

  // Same numbers, different name/source strings.
  expect_same_spec(load_vessel(kVessels / "idealized_ship_200m.toml"),
                   samples::idealized_ship(200.0), /*compare_text=*/false);
  VesselSpec iso = samples::idealized_ship();
  iso.drag_law = DragLaw::kIsotropic;
  const VesselSpec iso_file = load_vessel(kVessels / "isotropic_drag.toml");
  expect_same_spec(iso_file, iso, /*compare_text=*/false);
  EXPECT_EQ(iso_file.drag_law, DragLaw::kIsotropic);
  EXPECT_NE(iso_file.source.find("Treiber"), std::string::npos);
}

TEST(VesselFile, EveryShippedFileStartsWithACommentAndBuildsAModel) {
  std::size_t count = 0;
  for (const auto& item : fs::directory_iterator(kVessels)) {
    if (item.path().extension() != ".toml") continue;
    ++count;
    std::ifstream in(item.path());
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("# ", 0), 0u) << item.path() << " must start with a comment";
    EXPECT_NO_THROW(load_model(item.path())) << item.path();  // any form (registry.h)
  }
  EXPECT_GE(count, 4u);
}

// ─── round trips ────────────────────────────────────────────────────────────────────────────

TEST(VesselFile, RoundTripOfBothFormsIsExact) {
  for (const VesselSpec& s :
       {samples::idealized_ship(), samples::idealized_ship(37.5), samples::coupled_ship()}) {
    const std::string text = vessel_to_toml(s);
    expect_same_spec(parse_vessel(text, "roundtrip.toml"), s);
  }
  VesselSpec with_a33 = samples::idealized_ship();
  set_parameter(with_a33, "added_mass.a33_ratio", 0.41);
  const std::string text = vessel_to_toml(with_a33);
  EXPECT_NE(text.find("a33_ratio = 0.41"), std::string::npos) << text;
  expect_same_spec(parse_vessel(text, "a33.toml"), with_a33);
  // Unset a33_ratio is not written (a33 = a22 l_r² stays the rule after reloading).
  EXPECT_EQ(vessel_to_toml(samples::idealized_ship()).find("a33_ratio"), std::string::npos);
}

TEST(VesselFile, NumbersAreWrittenAsTomlFloats) {
  // Integral values get ".0", huge/tiny ones an exponent; none may read back as an integer.
  VesselSpec s = samples::coupled_ship();
  set_parameter(s, "rigid_body.iz", 1e22);
  set_parameter(s, "damping.d11c", 5e-324);  // smallest subnormal
  set_parameter(s, "damping.d12", -0.0);
  set_parameter(s, "damping.d21", 0.1 + 0.2);  // 0.30000000000000004
  const std::string text = vessel_to_toml(s);
  std::istringstream lines(text);
  std::string line;
  std::size_t numbers = 0;
  while (std::getline(lines, line)) {
    const auto eq = line.find(" = ");
    if (line.empty() || line[0] == '#' || line[0] == '[' || eq == std::string::npos) continue;
    const std::string value = line.substr(eq + 3);
    if (value[0] == '"') continue;
    ++numbers;
    EXPECT_NE(value.find_first_of(".e"), std::string::npos) << line;
  }
  EXPECT_EQ(numbers, parameter_names(s).size());
  EXPECT_NE(text.find("d12 = -0.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("d21 = 0.30000000000000004\n"), std::string::npos) << text;
  expect_same_spec(parse_vessel(text, "floats.toml"), s);
}

TEST(VesselFile, RoundTripAfterRandomSetChanges) {
  const std::uint64_t seed = 20201108;
  std::cout << "random --set round trip, seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> factor(0.5, 2.0), offset(-1.0, 1.0), unit(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    VesselSpec s = (trial % 2 == 0) ? samples::idealized_ship() : samples::coupled_ship();
    if (unit(rng) < 0.5) s.drag_law = DragLaw::kIsotropic;
    if (unit(rng) < 0.3) s.name = "ship \"Ψ\" \\ with\nnewline\tand tab " + std::to_string(trial);
    const auto names = parameter_names(s);
    const int changes = 1 + static_cast<int>(unit(rng) * 5.0);
    std::string applied;
    for (int c = 0; c < changes; ++c) {
      const std::string& key =
          names[std::uniform_int_distribution<std::size_t>(0, names.size() - 1)(rng)];
      const double old = get_parameter(s, key);
      // Scale non-zero values (keeps the vessel physical); give zero couplings a small value.
      const double value = old != 0.0 ? old * factor(rng) : 1e3 * offset(rng);
      // Through the text path of --set, with the value printed round-trip exact.
      const std::string assignment = key + "=" + fmt::format("{}", value);
      try {
        apply_override(s, assignment);
      } catch (const InvalidInput&) {
        continue;  // e.g. a negative value for a key that must be >= 0 is refused by --set
      }
      applied += " " + assignment;
    }
    try {
      const Vessel v(s);
    } catch (const InvalidInput&) {
      continue;  // a non-physical combination: the file would (correctly) be refused
    }
    SCOPED_TRACE("trial " + std::to_string(trial) + ":" + applied);
    expect_same_spec(parse_vessel(vessel_to_toml(s), "random.toml"), s);
    ++checked;
  }
  EXPECT_GT(checked, 250) << "too few physical random vessels to mean anything";
}

// ─── reading: defaults, integers, dotted keys, error lines ─────────────────────────────────

TEST(VesselFile, OnlyLengthIsRequiredAndTheRestDefaultsToTheNote) {
  const VesselSpec s = parse_vessel("form = \"idealized\"\nlength = 100.0\n", "min.toml");
  expect_same_spec(s, samples::idealized_ship());
}

TEST(VesselFile, IntegersAreAcceptedWhereFloatsAreExpected) {
  const VesselSpec s = parse_vessel(
      "form = \"idealized\"\nlength = 200\ndensity = 1025\n[damping]\ncdy = 1\n", "int.toml");
  EXPECT_EQ(get_parameter(s, "length"), 200.0);
  EXPECT_EQ(get_parameter(s, "density"), 1025.0);
  EXPECT_EQ(get_parameter(s, "damping.cdy"), 1.0);
}

TEST(VesselFile, DottedKeysAreTheSameAsSetKeys) {
  // The file key "added_mass.a22_ratio" at top level equals [added_mass] a22_ratio and --set.
  const VesselSpec dotted =
      parse_vessel("form = \"idealized\"\nlength = 100.0\nadded_mass.a22_ratio = 0.35\n", "d");
  VesselSpec set = samples::idealized_ship();
  apply_override(set, "added_mass.a22_ratio=0.35");
  expect_same_spec(dotted, set);
}

TEST(VesselFile, GeneralFormDefaultsUnlistedKeysToZero) {
  const VesselSpec s = parse_vessel(
      "form = \"general\"\n[rigid_body]\nmass = 2.0\niz = 3.0\n[added_mass]\na11 = 0.1\n"
      "a22 = 0.2\na33 = 0.3\n[damping]\nd11 = 1\nd22 = 2\nd33 = 3\n",
      "g.toml");
  ASSERT_FALSE(s.is_idealized());
  const Vessel v(s);
  EXPECT_EQ(v.mass_matrix()(0, 0), 2.1);
  EXPECT_EQ(v.mass_matrix()(2, 2), 3.3);
  EXPECT_EQ(v.mass_matrix()(1, 2), 0.0);  // x_g = 0, a23 = 0
  EXPECT_EQ(v.linear_damping()(2, 2), 3.0);
  EXPECT_EQ(v.quadratic_damping().norm(), 0.0);
}

TEST(VesselFile, ErrorsNameFileLineAndKey) {
  // Vessel's own check (I_z > m x_g²) mapped to the line of the key in the file.
  const std::string text =
      "form = \"general\"\n[rigid_body]\nmass = 1.0\nxg = 2.0\niz = 3.0\n[added_mass]\n"
      "a11 = 0\na22 = 0\na33 = 0\n[damping]\nd11 = 0\nd22 = 0\nd33 = 0\n";
  const std::string msg = message_of([&] { parse_vessel(text, "ship.toml"); });
  EXPECT_EQ(msg.rfind("ship.toml:5: key 'rigid_body.iz': ", 0), 0u) << msg;
  EXPECT_NE(msg.find("M_RB not positive definite"), std::string::npos) << msg;

  // Unknown key: suggestion and the valid keys of its table.
  const std::string unknown = message_of(
      [] { parse_vessel("form = \"idealized\"\nlength = 1.0\n[damping]\n\ncyd = 1\n", "u.toml"); });
  EXPECT_EQ(
      unknown.rfind("u.toml:5: key 'damping.cyd': unknown key (did you mean 'damping.cdy'?)", 0),
      0u)
      << unknown;
  EXPECT_NE(unknown.find("damping.r_ref"), std::string::npos) << unknown;

  // Missing required key: the line of its enclosing table.
  const std::string missing = message_of(
      [] { parse_vessel("form = \"general\"\n\n\n[rigid_body]\niz = 1.0\n", "m.toml"); });
  EXPECT_EQ(missing.rfind("m.toml:4: key 'rigid_body.mass': missing", 0), 0u) << missing;
}

// ─── loading and saving files ──────────────────────────────────────────────────────────────

TEST(VesselFile, SaveIsAtomicAndLoadsBack) {
  const fs::path dir = make_temp_dir("save");
  const fs::path file = dir / "ship.toml";
  { std::ofstream(file) << "old content\n"; }
  save_vessel(samples::coupled_ship(), file);
  expect_same_spec(load_vessel(file), samples::coupled_ship());
  // Only the target remains: the temporary file was renamed onto it.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);
  // A folder that does not exist: InvalidInput naming the file, and nothing is created.
  const fs::path bad = dir / "no_such_folder" / "ship.toml";
  const std::string msg = message_of([&] { save_vessel(samples::idealized_ship(), bad); });
  EXPECT_EQ(msg.rfind("cannot write " + bad.string(), 0), 0u) << msg;
  EXPECT_FALSE(fs::exists(bad.parent_path()));
  fs::remove_all(dir);
}

TEST(VesselFile, MissingAndOversizedFilesAreRefused) {
  const std::string missing = message_of([] { load_vessel("/nonexistent/ship.toml"); });
  EXPECT_EQ(missing.rfind("/nonexistent/ship.toml: cannot read", 0), 0u) << missing;

  const fs::path dir = make_temp_dir("big");
  const fs::path big = dir / "big.toml";
  {
    std::ofstream out(big);
    out << "form = \"idealized\"\nlength = 100.0\n";
    out << std::string((1u << 20), '#') << "\n";  // a comment making the file > 1 MiB
  }
  const std::string msg = message_of([&] { load_vessel(big); });
  EXPECT_EQ(msg.rfind(big.string() + ":1: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("1 MiB"), std::string::npos) << msg;
  // The same text through parse_vessel is refused too.
  std::ifstream in(big);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(message_of([&] { parse_vessel(text, "t"); }).find("1 MiB"), std::string::npos);
  fs::remove_all(dir);
}

// ─── scenarios ─────────────────────────────────────────────────────────────────────────────

TEST(ScenarioFile, NoteExampleHasTheNotesSetUp) {
  const Scenario sc = load_scenario(kScenarios / "note_example.toml");
  EXPECT_TRUE(sc.start_at_critical_speed);
  EXPECT_TRUE(sc.hold_surge_speed);
  ASSERT_FALSE(sc.vessel_file.empty());
  EXPECT_TRUE(fs::equivalent(sc.vessel_file, kVessels / "idealized_ship.toml")) << sc.vessel_file;
  EXPECT_EQ(sc.options.duration, 1800.0);
  EXPECT_EQ(sc.options.output_interval, 1.0);
  EXPECT_EQ(sc.options.integrator, Integrator::kAdaptive);
  EXPECT_EQ(sc.input.current.speed, 0.1);
  EXPECT_DOUBLE_EQ(sc.input.current.direction, std::numbers::pi / 4.0);
  ASSERT_EQ(sc.input.force.steps.size(), 3u);
  // The note's step times; the yaw-moment magnitude is ours (documented in the file).
  EXPECT_EQ(sc.input.force.steps[0].t, 100.0);
  EXPECT_EQ(sc.input.force.steps[1].t, 700.0);
  EXPECT_EQ(sc.input.force.steps[2].t, 1300.0);
  EXPECT_EQ(sc.input.force.steps[0].force, Vec3(0.0, 0.0, 2.0e6));
  EXPECT_EQ(sc.input.force.steps[1].force, Vec3(0.0, 0.0, -2.0e6));
  EXPECT_EQ(sc.input.force.steps[2].force, Vec3::Zero());
  EXPECT_EQ(sc.input.force.initial, Vec3::Zero());
  std::string why;
  EXPECT_TRUE(sc.options.is_valid(&why)) << why;
}

TEST(ScenarioFile, NoteExampleMagnitudeGivesAClearTurn) {
  // Checks the claim in the file's comment: r settles between 0.5 and 1 deg/s. The start at
  // u_crit of eq. (24) and the held surge speed (F_u = d11 u0 + d11q u0², the still-water surge
  // damping at u0) are applied here as `simulate --scenario` does.
  const Scenario sc = load_scenario(kScenarios / "note_example.toml");
  const Vessel v(load_vessel(sc.vessel_file));
  const Mat3& M = v.mass_matrix();
  const Mat3& D = v.linear_damping();
  const double a11 = v.added_mass()(0, 0), a22 = v.added_mass()(1, 1);
  const double u0 = std::sqrt(D(1, 1) * D(2, 2) / (M(0, 0) * (a22 - a11)));
  SimulationInput in = sc.input;
  in.nu0(0) = u0;
  const double fu = D(0, 0) * u0 + v.quadratic_damping()(0) * u0 * u0;
  in.force.initial(0) += fu;
  for (auto& s : in.force.steps) s.force(0) += fu;
  SimulationOptions opt = sc.options;
  opt.duration = 1000.0;
  const SimulationResult r = simulate(v, in, opt);
  ASSERT_TRUE(r.ok()) << r.brief_report();
  const double deg = 180.0 / std::numbers::pi;
  const double r_turn = r.samples.at(600).nu(2) * deg;      // t = 600 s, positive moment
  const double r_reverse = r.samples.at(1000).nu(2) * deg;  // t = 1000 s, negative moment
  EXPECT_GT(r_turn, 0.5);
  EXPECT_LT(r_turn, 1.0);
  EXPECT_LT(r_reverse, -0.5);
  EXPECT_GT(r_reverse, -1.0);
}

TEST(ScenarioFile, DefaultsAndVesselPathRelativeToTheScenario) {
  const Scenario straight = load_scenario(kScenarios / "straight_run.toml");
  EXPECT_TRUE(straight.vessel_file.empty());  // built-in ship
  EXPECT_EQ(straight.options.integrator, Integrator::kRk4);
  EXPECT_EQ(straight.input.nu0, Vec3(3.0, 0.0, 0.0));
  EXPECT_FALSE(straight.start_at_critical_speed);
  EXPECT_FALSE(straight.hold_surge_speed);
  EXPECT_EQ(straight.input.current.speed, 0.0);
  EXPECT_TRUE(straight.input.force.steps.empty());

  // "vessel" resolves against the scenario's folder, not the working directory.
  const fs::path dir = make_temp_dir("scenario");
  fs::create_directories(dir / "sub");
  save_vessel(samples::idealized_ship(150.0), dir / "ship.toml");
  { std::ofstream(dir / "sub" / "s.toml") << "duration = 5\nvessel = \"../ship.toml\"\n"; }
  const Scenario sc = load_scenario(dir / "sub" / "s.toml");
  EXPECT_TRUE(fs::equivalent(sc.vessel_file, dir / "ship.toml")) << sc.vessel_file;
  EXPECT_EQ(get_parameter(load_vessel(sc.vessel_file), "length"), 150.0);
  EXPECT_EQ(sc.options.duration, 5.0);  // an integer accepted as a float
  fs::remove_all(dir);
}

TEST(ScenarioFile, InitialForceAndOptionsAreRead) {
  const Scenario sc = parse_scenario(
      "duration = 20.0\noutput_interval = 0.5\nintegrator = \"rk4\"\ndt = 0.01\nabs_tol = 1e-6\n"
      "rel_tol = 0\nmin_step = 1e-10\nmax_steps = 1000\n[initial]\npose = [1, 2, 0.5]\n"
      "force = [1e5, 0, 0]\n",
      "opts.toml");
  EXPECT_EQ(sc.options.output_interval, 0.5);
  EXPECT_EQ(sc.options.dt, 0.01);
  EXPECT_EQ(sc.options.abs_tol, 1e-6);
  EXPECT_EQ(sc.options.rel_tol, 0.0);
  EXPECT_EQ(sc.options.min_step, 1e-10);
  EXPECT_EQ(sc.options.max_steps, 1000);
  EXPECT_EQ(sc.input.p0, Vec3(1.0, 2.0, 0.5));
  EXPECT_EQ(sc.input.force.initial, Vec3(1e5, 0.0, 0.0));
  EXPECT_EQ(sc.input.force.at(3.0), Vec3(1e5, 0.0, 0.0));
}

}  // namespace
}  // namespace shipstab
