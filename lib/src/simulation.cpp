#include "shipstab/simulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>

namespace shipstab {

namespace odeint = boost::numeric::odeint;
using State = std::array<double, 6>;  // [x, y, ψ, u, v, r]

Vec3 ForceSchedule::at(double t) const {
  Vec3 f = initial;
  for (const auto& s : steps) {
    if (s.t > t) break;
    f = s.force;
  }
  return f;
}

void ForceSchedule::validate() const {
  require_finite(initial, "initial force");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    require_finite(steps[k].t, fmt::format("force step {} time", k + 1));
    require_finite(steps[k].force, fmt::format("force step {} force", k + 1));
    if (k > 0 && steps[k].t <= steps[k - 1].t)
      throw InvalidInput(fmt::format("force step {} time {} must be after step {} time {}", k + 1,
                                     steps[k].t, k, steps[k - 1].t));
  }
}

std::string_view to_string(Integrator integrator) {
  return integrator == Integrator::kRk4 ? "rk4" : "adaptive";
}

std::string_view to_string(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::kSuccess:
      return "success";
    case SimulationStatus::kNonFinite:
      return "non-finite state";
    case SimulationStatus::kStepUnderflow:
      return "step-size underflow";
    case SimulationStatus::kTooManySteps:
      return "too many steps";
  }
  return "unknown";
}

bool SimulationOptions::is_valid(std::string* why) const {
  auto fail = [&](std::string text) {
    if (why) *why = std::move(text);
    return false;
  };
  if (!std::isfinite(duration) || duration <= 0.0)
    return fail(fmt::format("duration must be > 0, got {}", duration));
  if (!std::isfinite(output_interval) || output_interval <= 0.0)
    return fail(fmt::format("output interval must be > 0, got {}", output_interval));
  if (output_interval > duration)
    return fail(fmt::format("output interval {} s must not exceed the duration {} s",
                            output_interval, duration));
  if (!std::isfinite(dt) || dt <= 0.0) return fail(fmt::format("dt must be > 0, got {}", dt));
  if (!std::isfinite(abs_tol) || abs_tol <= 0.0)
    return fail(fmt::format("absolute tolerance must be > 0, got {}", abs_tol));
  if (!std::isfinite(rel_tol) || rel_tol < 0.0)
    return fail(fmt::format("relative tolerance must be >= 0, got {}", rel_tol));
  if (!std::isfinite(min_step) || min_step <= 0.0)
    return fail(fmt::format("minimum step must be > 0, got {}", min_step));
  if (max_steps <= 0) return fail(fmt::format("max steps must be > 0, got {}", max_steps));
  if (duration / output_interval > 1e8)
    return fail(fmt::format("duration / output interval = {:.3g} samples is more than 1e8",
                            duration / output_interval));
  return true;
}

std::string SimulationResult::brief_report() const {
  return fmt::format("{}: {} samples to t = {} s, {} steps ({} rejected){}{}", to_string(status),
                     samples.size(), final_time, steps, rejected_steps, message.empty() ? "" : ": ",
                     message);
}

namespace {

struct System {
  const Vessel* vessel;
  const Current* current;
  Vec3 force;
  void operator()(const State& x, State& dxdt, double /*t*/) const {
    const Vec3 p(x[0], x[1], x[2]);
    const Vec3 nu(x[3], x[4], x[5]);
    const StateDerivative d = dynamics(*vessel, *current, p, nu, force);
    dxdt = {d.p_dot(0), d.p_dot(1), d.p_dot(2), d.nu_dot(0), d.nu_dot(1), d.nu_dot(2)};
  }
};

bool finite(const State& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

Sample make_sample(double t, const State& x, const Vec3& force) {
  return Sample{t, Vec3(x[0], x[1], wrap_angle(x[2])), Vec3(x[3], x[4], x[5]), force};
}

// Output times 0, Δ, 2Δ, ... and the duration itself.
std::vector<double> output_times(const SimulationOptions& o) {
  std::vector<double> times;
  const auto n = static_cast<long>(std::floor(o.duration / o.output_interval + 1e-9));
  times.reserve(static_cast<std::size_t>(n) + 2);
  for (long k = 0; k <= n; ++k) times.push_back(static_cast<double>(k) * o.output_interval);
  if (o.duration - times.back() > 1e-9 * o.duration)
    times.push_back(o.duration);
  else
    times.back() = std::min(times.back(), o.duration);
  return times;
}

}  // namespace

void rk4_step(const Vessel& vessel, const Current& current, const Vec3& force, double dt, Vec3& p,
              Vec3& nu) {
  static thread_local odeint::runge_kutta4<State> stepper;
  State x{p(0), p(1), p(2), nu(0), nu(1), nu(2)};
  stepper.do_step(System{&vessel, &current, force}, x, 0.0, dt);
  p << x[0], x[1], x[2];
  nu << x[3], x[4], x[5];
}

SimulationResult simulate(const Vessel& vessel, const SimulationInput& input,
                          const SimulationOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(why);
  require_finite(input.p0, "initial pose");
  require_finite(input.nu0, "initial velocity");
  require_finite(input.current.speed, "current speed");
  require_finite(input.current.direction, "current direction");
  if (input.current.speed < 0.0)
    throw InvalidInput(fmt::format("current speed must be >= 0, got {}", input.current.speed));
  input.force.validate();

  SimulationResult result;
  const std::vector<double> times = output_times(options);
  result.samples.reserve(times.size());

  // Segment boundaries: 0, each force step inside (0, duration), duration.
  std::vector<double> bounds{0.0};
  for (const auto& s : input.force.steps)
    if (s.t > 0.0 && s.t < options.duration) bounds.push_back(s.t);
  bounds.push_back(options.duration);

  State x{input.p0(0), input.p0(1), input.p0(2), input.nu0(0), input.nu0(1), input.nu0(2)};
  std::size_t next_out = 0;
  auto fail = [&](SimulationStatus status, std::string message, double t) {
    result.status = status;
    result.message = std::move(message);
    result.final_time = t;
    return result;
  };

  auto time_tol = [](double t) { return 1e-9 * std::max(1.0, std::abs(t)); };
  // Emits every output sample whose time has been reached by the state x at time t.
  auto emit_reached = [&](double t, const State& state) {
    while (next_out < times.size() && times[next_out] <= t + time_tol(t)) {
      result.samples.push_back(
          make_sample(times[next_out], state, input.force.at(times[next_out])));
      ++next_out;
    }
  };

  for (std::size_t seg = 0; seg + 1 < bounds.size(); ++seg) {
    const double t_a = bounds[seg], t_b = bounds[seg + 1];
    const System system{&vessel, &input.current, input.force.at(t_a)};

    if (options.integrator == Integrator::kRk4) {
      odeint::runge_kutta4<State> stepper;
      double t = t_a;
      emit_reached(t, x);
      // March between consecutive event times (outputs and the segment end) in equal steps
      // no longer than dt, so every output sample lies on the integration grid.
      while (t < t_b - time_tol(t_b)) {
        const double t_event = std::min(t_b, next_out < times.size() ? times[next_out] : t_b);
        const long n =
            std::max(1L, static_cast<long>(std::ceil((t_event - t) / options.dt - 1e-9)));
        const double h = (t_event - t) / static_cast<double>(n);
        for (long k = 0; k < n; ++k) {
          if (result.steps >= options.max_steps)
            return fail(SimulationStatus::kTooManySteps,
                        fmt::format("more than {} steps at t = {} s", options.max_steps, t), t);
          stepper.do_step(system, x, t, h);
          ++result.steps;
          t = (k + 1 == n) ? t_event : t + h;
          if (!finite(x))
            return fail(SimulationStatus::kNonFinite,
                        fmt::format("state became non-finite at t = {} s", t), t);
        }
        emit_reached(t, x);
      }
      result.final_time = t_b;
    } else {
      auto stepper = odeint::make_dense_output(options.abs_tol, options.rel_tol,
                                               odeint::runge_kutta_dopri5<State>());
      stepper.initialize(x, t_a, std::min(options.dt, t_b - t_a));
      State out{};
      // Output samples that fall in [t_a, t_b] (the segment's start only for the first one).
      auto emit_until = [&](double t_limit) {
        while (next_out < times.size() && times[next_out] <= t_limit) {
          stepper.calc_state(times[next_out], out);
          result.samples.push_back(
              make_sample(times[next_out], out, input.force.at(times[next_out])));
          ++next_out;
        }
      };
      emit_reached(t_a, x);
      while (stepper.current_time() < t_b) {
        if (result.steps + result.rejected_steps >= options.max_steps)
          return fail(SimulationStatus::kTooManySteps,
                      fmt::format("more than {} steps at t = {} s", options.max_steps,
                                  stepper.current_time()),
                      stepper.current_time());
        try {
          stepper.do_step(system);
        } catch (const odeint::step_adjustment_error& e) {
          return fail(SimulationStatus::kStepUnderflow,
                      fmt::format("step size could not be adjusted at t = {} s: {}",
                                  stepper.current_time(), e.what()),
                      stepper.current_time());
        }
        ++result.steps;
        const State& xs = stepper.current_state();
        if (!finite(xs) || !std::isfinite(stepper.current_time_step()))
          return fail(SimulationStatus::kNonFinite,
                      fmt::format("state became non-finite at t = {} s", stepper.current_time()),
                      stepper.current_time());
        if (stepper.current_time() < t_b && stepper.current_time_step() < options.min_step)
          return fail(
              SimulationStatus::kStepUnderflow,
              fmt::format("step size {:.3g} s below the minimum {:.3g} s at t = {} s",
                          stepper.current_time_step(), options.min_step, stepper.current_time()),
              stepper.current_time());
        emit_until(std::min(stepper.current_time(), t_b));
      }
      stepper.calc_state(t_b, x);
      emit_reached(t_b, x);
      result.final_time = t_b;
    }
  }
  return result;
}

}  // namespace shipstab
