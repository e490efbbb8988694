// Benchmarks of the core model: one state derivative, one RK4 step (library and hand-written
// yardstick), and the note's 1800 s example with the adaptive integrator.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "alloc_counter.h"
#include "shipstab/simulation.h"

namespace {

using namespace shipstab;

const Current kCurrent{0.1, std::numbers::pi / 4};  // the note's example current
const Vec3 kForce(3e5, 0.0, 1e7);

// Fails the benchmark if the timed loop allocated on the heap.
void require_no_allocation(benchmark::State& state, std::size_t before, const char* what) {
  const std::size_t n = bench::allocations() - before;
  state.counters["heap_allocs"] = static_cast<double>(n);
  if (n != 0) state.SkipWithError(what);
}

void BM_Dynamics(benchmark::State& state) {
  const Vessel vessel;
  Vec3 p(0, 0, 0.3), nu(4.5, -0.1, 0.01);
  const std::size_t before = bench::allocations();
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(nu);
    auto d = dynamics(vessel, kCurrent, p, nu, kForce);
    benchmark::DoNotOptimize(d);
  }
  require_no_allocation(state, before, "dynamics() allocated");
}
BENCHMARK(BM_Dynamics);

void BM_Rk4Step(benchmark::State& state) {
  const Vessel vessel;
  Vec3 p(0, 0, 0.3), nu(4.5, -0.1, 0.01);
  rk4_step(vessel, kCurrent, kForce, 0.05, p, nu);  // construct the thread-local stepper first
  const std::size_t before = bench::allocations();
  for (auto _ : state) {
    rk4_step(vessel, kCurrent, kForce, 0.05, p, nu);
    benchmark::DoNotOptimize(nu);
  }
  require_no_allocation(state, before, "rk4_step() allocated");
}
BENCHMARK(BM_Rk4Step);

// The yardstick: the idealized ship's eq. (9) with current written as plain scalar code, and a
// classic RK4 step over a double[6] — what a careful C programmer would write by hand.
struct Plain {
  double m11, m22, m33, a11, a22, a33, m, d11, d22, d33, d11q, d22q, d33q, Uc, bc;
};
inline void plain_f(const Plain& s, const double x[6], const double F[3], double dx[6]) {
  const double c = std::cos(x[2]), sn = std::sin(x[2]);
  const double ca = std::cos(s.bc - x[2]), sa = std::sin(s.bc - x[2]);
  const double u = x[3], v = x[4], r = x[5];
  const double ur = u - s.Uc * ca, vr = v - s.Uc * sa;
  const double ucd = s.Uc * sa * r, vcd = -s.Uc * ca * r;
  dx[0] = c * u - sn * v;
  dx[1] = sn * u + c * v;
  dx[2] = r;
  dx[3] =
      (F[0] - (s.d11 + s.d11q * std::abs(ur)) * ur + s.m * v * r + s.a22 * vr * r + s.a11 * ucd) /
      s.m11;
  dx[4] =
      (F[1] - (s.d22 + s.d22q * std::abs(vr)) * vr - s.m * u * r - s.a11 * ur * r + s.a22 * vcd) /
      s.m22;
  dx[5] = (F[2] - (s.d33 + s.d33q * std::abs(r)) * r - (s.a22 - s.a11) * ur * vr) / s.m33;
}

void BM_Rk4StepHandWritten(benchmark::State& state) {
  const Vessel vessel;
  const Mat3& M = vessel.mass_matrix();
  const Mat3& Ma = vessel.added_mass();
  const Plain s{M(0, 0),
                M(1, 1),
                M(2, 2),
                Ma(0, 0),
                Ma(1, 1),
                Ma(2, 2),
                vessel.mass(),
                vessel.linear_damping()(0, 0),
                vessel.linear_damping()(1, 1),
                vessel.linear_damping()(2, 2),
                vessel.quadratic_damping()(0),
                vessel.quadratic_damping()(1),
                vessel.quadratic_damping()(2),
                kCurrent.speed,
                kCurrent.direction};
  const double F[3] = {kForce(0), kForce(1), kForce(2)};
  double x[6] = {0, 0, 0.3, 4.5, -0.1, 0.01};
  const double h = 0.05;
  for (auto _ : state) {
    double k1[6], k2[6], k3[6], k4[6], t[6];
    plain_f(s, x, F, k1);
    for (int i = 0; i < 6; ++i) t[i] = x[i] + 0.5 * h * k1[i];
    plain_f(s, t, F, k2);
    for (int i = 0; i < 6; ++i) t[i] = x[i] + 0.5 * h * k2[i];
    plain_f(s, t, F, k3);
    for (int i = 0; i < 6; ++i) t[i] = x[i] + h * k3[i];
    plain_f(s, t, F, k4);
    for (int i = 0; i < 6; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Rk4StepHandWritten);

// The note's example: start at u_crit, current 0.1 m/s at π/4, yaw steps at 100, 700, 1300 s.
void BM_AdaptiveNoteExample(benchmark::State& state) {
  const Vessel vessel;
  SimulationInput in;
  in.nu0 = Vec3(4.558, 0.0, 0.0);
  in.current = kCurrent;
  const double thrust = damping_force(vessel, in.nu0)(0);
  in.force.initial = Vec3(thrust, 0, 0);
  in.force.steps = {
      {100.0, Vec3(thrust, 0, 5e6)}, {700.0, Vec3(thrust, 0, -5e6)}, {1300.0, Vec3(thrust, 0, 0)}};
  SimulationOptions opt;
  opt.duration = 1800.0;
  long steps = 0;
  for (auto _ : state) {
    const auto res = simulate(vessel, in, opt);
    if (!res.ok()) state.SkipWithError("simulation failed");
    steps = res.steps;
    benchmark::DoNotOptimize(res.samples.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_AdaptiveNoteExample)->Unit(benchmark::kMillisecond);

}  // namespace
