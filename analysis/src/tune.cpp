// Added-mass tuning with NLopt (see tune.h). Uses NLopt's C API so that no exception crosses
// the optimiser: the objective catches everything, stores the reason, calls nlopt_force_stop and
// the run is reported afterwards (NLopt 2.7.1 loses exception types).
#include "shipstab/analysis/tune.h"

#include <fmt/format.h>
#include <nlopt.h>

#include "shipstab/analysis/steady_turn.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

namespace shipstab::analysis {

namespace {

struct AlgorithmInfo {
  TuneAlgorithm algorithm;
  std::string_view name;
  nlopt_algorithm nlopt;
  bool gradient;
};
constexpr std::array<AlgorithmInfo, 8> kAlgorithms{{
    {TuneAlgorithm::kBobyqa, "LN_BOBYQA", NLOPT_LN_BOBYQA, false},
    {TuneAlgorithm::kCobyla, "LN_COBYLA", NLOPT_LN_COBYLA, false},
    {TuneAlgorithm::kNelderMead, "LN_NELDERMEAD", NLOPT_LN_NELDERMEAD, false},
    {TuneAlgorithm::kSbplx, "LN_SBPLX", NLOPT_LN_SBPLX, false},
    {TuneAlgorithm::kSlsqp, "LD_SLSQP", NLOPT_LD_SLSQP, true},
    {TuneAlgorithm::kMma, "LD_MMA", NLOPT_LD_MMA, true},
    {TuneAlgorithm::kCcsaq, "LD_CCSAQ", NLOPT_LD_CCSAQ, true},
    {TuneAlgorithm::kLbfgs, "LD_LBFGS", NLOPT_LD_LBFGS, true},
}};

const AlgorithmInfo& info(TuneAlgorithm a) {
  for (const auto& i : kAlgorithms)
    if (i.algorithm == a) return i;
  return kAlgorithms[0];
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::string_view to_string(TuneAlgorithm algorithm) {
  return info(algorithm).name;
}

std::optional<TuneAlgorithm> parse_tune_algorithm(std::string_view name) {
  std::string upper;
  for (const char c : name) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  std::string_view text = upper;
  if (text.starts_with("NLOPT_")) text.remove_prefix(6);
  for (const auto& i : kAlgorithms)
    if (i.name == text) return i.algorithm;
  return std::nullopt;
}

bool is_gradient_based(TuneAlgorithm algorithm) {
  return info(algorithm).gradient;
}

std::string tune_algorithm_names() {
  std::string out;
  for (const auto& i : kAlgorithms) {
    if (!out.empty()) out += ", ";
    out += i.name;
  }
  return out;
}

std::string_view to_string(TuneStatus status) {
  switch (status) {
    case TuneStatus::kTargetsMet:
      return "targets met";
    case TuneStatus::kNotReachable:
      return "target not reachable";
    case TuneStatus::kMaxEvaluations:
      return "max evaluations reached";
    case TuneStatus::kObjectiveFailed:
      return "objective failed";
    case TuneStatus::kOptimizerFailure:
      return "optimizer failure";
    case TuneStatus::kInvalid:
      break;
  }
  return "invalid input";
}

std::string resolve_added_mass_key(const VesselSpec& spec, std::string_view name) {
  static constexpr std::array<std::string_view, 3> kDiagonal{"a11", "a22", "a33"};
  static constexpr std::array<std::string_view, 3> kCoupling{"a12", "a13", "a23"};
  const bool idealized = spec.is_idealized();
  for (const auto d : kDiagonal) {
    if (name == d)
      return idealized ? fmt::format("added_mass.{}_ratio", d) : fmt::format("added_mass.{}", d);
  }
  for (const auto c : kCoupling) {
    if (name == c) {
      if (idealized)
        throw InvalidInput(fmt::format(
            "parameter '{}': the idealized ship has no added-mass coupling terms (use a general "
            "vessel file); free a11, a22 or a33",
            name));
      return fmt::format("added_mass.{}", c);
    }
  }
  if (name.starts_with("added_mass.")) {
    const auto names = parameter_names(spec);
    if (std::find(names.begin(), names.end(), name) != names.end()) return std::string(name);
  }
  throw InvalidInput(fmt::format(
      "parameter '{}' is not an added-mass parameter of this {} vessel (valid: a11, a22, a33{}, or "
      "the full key added_mass.{})",
      name, idealized ? "idealized" : "general", idealized ? "" : ", a12, a13, a23",
      idealized ? "aII_ratio" : "aIJ"));
}

bool TuneOptions::is_valid(std::string* why) const {
  auto fail = [&](std::string text) {
    if (why) *why = std::move(text);
    return false;
  };
  if (max_evaluations < 1)
    return fail(fmt::format("max_evaluations must be >= 1, got {}", max_evaluations));
  if (!(x_tol_rel > 0.0) || !std::isfinite(x_tol_rel))
    return fail(fmt::format("x_tol_rel must be > 0, got {}", x_tol_rel));
  if (!(f_tol_abs >= 0.0) || !std::isfinite(f_tol_abs))
    return fail(fmt::format("f_tol_abs must be >= 0, got {}", f_tol_abs));
  if (!std::isfinite(f_stop)) return fail("f_stop must be finite");
  if (!(initial_step > 0.0 && initial_step <= 1.0))
    return fail(fmt::format("initial_step must be in (0, 1], got {}", initial_step));
  if (!(target_tol > 0.0) || !std::isfinite(target_tol))
    return fail(fmt::format("target_tol must be > 0, got {}", target_tol));
  if (!(fd_step > 0.0 && fd_step < 0.1))
    return fail(fmt::format("fd_step must be in (0, 0.1), got {}", fd_step));
  if (!(infeasible_penalty > 0.0) || !std::isfinite(infeasible_penalty))
    return fail(fmt::format("infeasible_penalty must be > 0, got {}", infeasible_penalty));
  std::string inner;
  if (!critical_speed.is_valid(&inner)) return fail("critical_speed options: " + inner);
  return true;
}

CriticalSpeedMeasure critical_speed_measure(const Model& model,
                                            const CriticalSpeedOptions& options) {
  const CriticalSpeedResult cs = critical_speed(model, options);
  CriticalSpeedMeasure m;
  if (cs.usable() && cs.u_crit) {
    m.u = *cs.u_crit;
    m.exact = true;
    m.note = "numerical root";
    return m;
  }
  const bool stable =
      cs.kind == CrossingKind::kNone || cs.kind == CrossingKind::kStableAtEverySpeed;
  const bool unstable = cs.kind == CrossingKind::kUnstableThroughout ||
                        cs.kind == CrossingKind::kUnstableAtEverySpeed;
  if (cs.status != SolverStatus::kNoCrossing || (!stable && !unstable))
    throw NumericalFailure("critical speed: " + cs.message);
  const double cap = 100.0 * options.u_max;
  const auto g = [&](double u) { return max_real_eigenvalue(model, u, options.subsystem); };
  const auto* vessel = dynamic_cast<const Vessel*>(&model);
  if (stable) {
    // Stable throughout the range: eq. (24) continues the root smoothly where it applies.
    if (options.subsystem == Subsystem::kSwayYaw && vessel) {
      if (const auto cf = critical_speed_closed_form(*vessel)) {
        m.u = std::min(*cf, cap);
        m.note =
            fmt::format("no crossing below u_max = {} m/s; eq. (24) continuation", options.u_max);
        return m;
      }
    }
    const double u = options.u_max;
    const double h = 1e-4 * u;
    const double g0 = g(u);
    const double slope = (g(u + h) - g(u - h)) / (2.0 * h);
    m.u = slope > 0.0 ? std::min(u - g0 / slope, cap) : cap;
    m.note = fmt::format("no crossing below u_max = {} m/s; linear extrapolation of max Re λ",
                         options.u_max);
    return m;
  }
  // Unstable already at u_min: extrapolate the root below the range, not below 0.
  const double u = options.u_min;
  const double h = 0.5 * u;
  const double g0 = g(u);
  const double slope = (g(u + h) - g(u - h)) / (2.0 * h);
  m.u = slope > 0.0 ? std::max(u - g0 / slope, 0.0) : 0.0;
  m.note = fmt::format("unstable already at u_min = {} m/s; linear extrapolation of max Re λ",
                       options.u_min);
  return m;
}

namespace {

struct Param {
  std::string key;
  double lo, hi, initial;
  bool fixed;
};

struct Term {
  std::string name;
  double target;
  double scale;
  double weight;
  enum Kind { kCriticalSpeed, kGrowthRate, kPivot, kCustom } kind;
  std::size_t custom_index{0};
};

struct PointEval {
  bool feasible{true};
  std::string infeasible_reason{};
  std::vector<double> achieved{};
  std::vector<double> residual{};
  std::vector<std::string> notes{};
  double f{0.0};
};

struct Problem {
  const Model* base{nullptr};
  std::vector<Param> params;
  std::vector<std::size_t> free_index;  // indices into params of the optimised ones
  std::vector<Term> terms;
  const TuneTargets* targets;
  TuneOptions options;
};

std::unique_ptr<Model> model_at(const Problem& p, const std::vector<double>& values) {
  std::vector<std::string> keys;
  keys.reserve(p.params.size());
  for (const auto& prm : p.params) keys.push_back(prm.key);
  return model_with(*p.base, keys, values);
}

std::vector<double> values_from_z(const Problem& p, const double* z) {
  std::vector<double> values;
  values.reserve(p.params.size());
  for (const auto& prm : p.params) values.push_back(prm.initial);
  for (std::size_t j = 0; j < p.free_index.size(); ++j) {
    const auto& prm = p.params[p.free_index[j]];
    values[p.free_index[j]] = prm.lo + z[j] * (prm.hi - prm.lo);
  }
  return values;
}

std::string describe(const Problem& p, const std::vector<double>& values) {
  std::string out;
  for (std::size_t i = 0; i < p.params.size(); ++i) {
    if (!out.empty()) out += ", ";
    out += fmt::format("{} = {}", p.params[i].key, values[i]);
  }
  return out;
}

PointEval infeasible(const Problem& p, const char* reason) {
  PointEval e;
  e.feasible = false;
  e.infeasible_reason = reason;
  e.f = p.options.infeasible_penalty;
  return e;
}

// The achieved value of one target on a model, and how it was measured.
double achieved(const Problem& p, const Term& t, const Model& model, std::string& note) {
  switch (t.kind) {
    case Term::kCriticalSpeed: {
      auto m = critical_speed_measure(model, p.options.critical_speed);
      note = std::move(m.note);
      return m.u;
    }
    case Term::kGrowthRate:
      return max_real_eigenvalue(model, p.targets->growth_rate->u0,
                                 p.options.critical_speed.subsystem);
    case Term::kPivot: {
      // steady_turn takes the matrix vessel (checked in make_terms).
      const auto& pt = *p.targets->pivot;
      const SteadyTurnResult turn =
          steady_turn(dynamic_cast<const Vessel&>(model), Current{}, pt.u, pt.r);
      if (!turn.usable() || !turn.equilibrium.pivot_point)
        throw NumericalFailure(
            fmt::format("steady turn at u = {} m/s, r = {} rad/s: {}", pt.u, pt.r, turn.message));
      return *turn.equilibrium.pivot_point;
    }
    case Term::kCustom:
      break;
  }
  const CustomTarget& c = p.targets->custom[t.custom_index];
  if (c.evaluate_model) return c.evaluate_model(model);
  return c.evaluate(dynamic_cast<const Vessel&>(model));
}

// Evaluates the targets at `values`. InvalidInput (the model rejects the point, or a target
// says the point is not admissible) marks the point infeasible; any other exception propagates.
PointEval evaluate(const Problem& p, const std::vector<double>& values) {
  std::unique_ptr<Model> model;
  try {
    model = model_at(p, values);
  } catch (const InvalidInput& ex) {
    return infeasible(p, ex.what());
  }
  PointEval e;
  try {
    for (const auto& t : p.terms) {
      std::string note;
      const double a = achieved(p, t, *model, note);
      if (!std::isfinite(a))
        throw NumericalFailure(
            fmt::format("target '{}' evaluated to {} at {}", t.name, a, describe(p, values)));
      e.achieved.push_back(a);
      e.residual.push_back((a - t.target) / t.scale);
      e.notes.push_back(std::move(note));
    }
  } catch (const InvalidInput& ex) {
    return infeasible(p, ex.what());
  }
  e.f = 0.0;
  for (std::size_t i = 0; i < p.terms.size(); ++i)
    e.f += p.terms[i].weight * e.residual[i] * e.residual[i];
  return e;
}

// ∂u_crit/∂(free parameter) from eq. (24) (stability.h critical_speed_derivative_closed_form),
// used for the idealized ship's keys (as the tuner always has); nullopt where it does not apply.
std::optional<double> critical_speed_derivative(const Problem& p, const Model& model,
                                                const std::string& key) {
  const auto* vessel = dynamic_cast<const Vessel*>(&model);
  if (!vessel || !vessel->spec().is_idealized() ||
      p.options.critical_speed.subsystem != Subsystem::kSwayYaw)
    return std::nullopt;
  return critical_speed_derivative_closed_form(*vessel, key);
}

struct Context {
  const Problem* problem{nullptr};
  nlopt_opt opt{nullptr};
  std::optional<std::string> failure{};
  int evaluations{0};
  int model_evaluations{0};
  int infeasible{0};
  std::string last_infeasible{};
  std::vector<TuneHistoryEntry> history{};
  std::vector<double> best_values{};
  double best_f{std::numeric_limits<double>::infinity()};
};

// ∂r_i/∂z_j by central differences (one-sided next to an infeasible neighbour) into dr[i] for
// the terms without an analytic derivative.
void difference_residuals(Context& c, const double* z, std::size_t j, const PointEval& at,
                          std::vector<std::optional<double>>& dr) {
  const Problem& p = *c.problem;
  const double h = p.options.fd_step;
  std::vector<double> zz(z, z + p.free_index.size());
  const double zp = std::min(z[j] + h, 1.0);
  const double zm = std::max(z[j] - h, 0.0);
  zz[j] = zp;
  const PointEval ep = evaluate(p, values_from_z(p, zz.data()));
  zz[j] = zm;
  const PointEval em = evaluate(p, values_from_z(p, zz.data()));
  c.model_evaluations += 2;
  for (std::size_t i = 0; i < p.terms.size(); ++i) {
    if (dr[i]) continue;
    if (ep.feasible && em.feasible)
      dr[i] = (ep.residual[i] - em.residual[i]) / (zp - zm);
    else if (ep.feasible)
      dr[i] = (ep.residual[i] - at.residual[i]) / (zp - z[j]);
    else if (em.feasible)
      dr[i] = (at.residual[i] - em.residual[i]) / (z[j] - zm);
    else
      dr[i] = 0.0;
  }
}

void gradient(Context& c, const double* z, const PointEval& at, double* grad) {
  const Problem& p = *c.problem;
  const std::size_t n = p.free_index.size();
  std::fill(grad, grad + n, 0.0);
  if (!at.feasible) return;
  const std::unique_ptr<Model> model = model_at(p, values_from_z(p, z));
  for (std::size_t j = 0; j < n; ++j) {
    const auto& prm = p.params[p.free_index[j]];
    const double width = prm.hi - prm.lo;
    // Analytic eq. (24) derivative for the critical-speed term where it applies.
    std::vector<std::optional<double>> dr(p.terms.size());
    bool need_fd = false;
    for (std::size_t i = 0; i < p.terms.size(); ++i) {
      if (p.terms[i].kind == Term::kCriticalSpeed) {
        if (const auto du = critical_speed_derivative(p, *model, prm.key))
          dr[i] = *du * width / p.terms[i].scale;
      }
      if (!dr[i]) need_fd = true;
    }
    if (need_fd) difference_residuals(c, z, j, at, dr);
    for (std::size_t i = 0; i < p.terms.size(); ++i)
      grad[j] += 2.0 * p.terms[i].weight * at.residual[i] * *dr[i];
  }
}

void check_gradient(const Problem& p, unsigned n, const double* grad,
                    const std::vector<double>& values) {
  for (unsigned j = 0; j < n; ++j)
    if (!std::isfinite(grad[j]))
      throw NumericalFailure(
          fmt::format("gradient component {} is {} at {}", j, grad[j], describe(p, values)));
}

double objective(unsigned n, const double* z, double* grad, void* data) {
  auto& c = *static_cast<Context*>(data);
  const Problem& p = *c.problem;
  ++c.evaluations;
  TuneHistoryEntry entry;
  entry.evaluation = c.evaluations;
  try {
    const std::vector<double> values = values_from_z(p, z);
    entry.values = values;
    const PointEval e = evaluate(p, values);
    ++c.model_evaluations;
    entry.objective = e.f;
    entry.feasible = e.feasible;
    if (!e.feasible) {
      ++c.infeasible;
      c.last_infeasible = e.infeasible_reason;
    }
    if (!std::isfinite(e.f))
      throw NumericalFailure(fmt::format("objective is {} at {}", e.f, describe(p, values)));
    if (grad) {
      gradient(c, z, e, grad);
      check_gradient(p, n, grad, values);
    }
    if (e.feasible && e.f < c.best_f) {
      c.best_f = e.f;
      c.best_values = values;
    }
    c.history.push_back(std::move(entry));
    return e.f;
  } catch (const std::exception& ex) {
    c.failure = fmt::format("evaluation {}: {}", c.evaluations, ex.what());
  } catch (...) {
    c.failure = fmt::format("evaluation {}: unknown exception", c.evaluations);
  }
  entry.objective = kNaN;
  entry.feasible = false;
  c.history.push_back(std::move(entry));
  nlopt_force_stop(c.opt);
  if (grad) std::fill(grad, grad + n, 0.0);
  return p.options.infeasible_penalty;
}

std::string nlopt_name(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "SUCCESS";
    case NLOPT_STOPVAL_REACHED:
      return "STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED:
      return "FTOL_REACHED";
    case NLOPT_XTOL_REACHED:
      return "XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED:
      return "MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED:
      return "MAXTIME_REACHED";
    case NLOPT_FAILURE:
      return "FAILURE";
    case NLOPT_INVALID_ARGS:
      return "INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED:
      return "ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP:
      return "FORCED_STOP";
    default:
      return fmt::format("result {}", static_cast<int>(r));
  }
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidInput(message);
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

// Today's default bounds of the matrix vessel's absolute added-mass keys, which depend on the
// vessel's rigid-body mass and so cannot live in the static parameter table: [0, 2 M_RB,ii] for
// a diagonal term, ±½ sqrt(M_RB,ii M_RB,jj) for a coupling. (The idealized ship's ratio keys
// carry [0, 2] in the table itself.) nullopt for every other key and model.
std::optional<std::pair<double, double>> vessel_added_mass_bounds(const Model& model,
                                                                  std::string_view key) {
  const auto* vessel = dynamic_cast<const Vessel*>(&model);
  if (!vessel || vessel->spec().is_idealized() || !key.starts_with("added_mass.a"))
    return std::nullopt;
  const std::string_view term = key.substr(std::string_view("added_mass.").size());
  if (term.size() != 3) return std::nullopt;
  const int i = term[1] - '1', j = term[2] - '1';
  if (i < 0 || i > 2 || j < 0 || j > 2) return std::nullopt;
  const Mat3& m_rb = vessel->rigid_body_mass();
  if (i == j) return std::pair{0.0, 2.0 * m_rb(i, i)};
  const double half = 0.5 * std::sqrt(m_rb(i, i) * m_rb(j, j));
  return std::pair{-half, half};
}

// Free parameters: keys (aliases resolved), bounds (the table's default, or FreeParameter's),
// starting values clipped into the bounds.
void make_params(const Model& model, const std::vector<FreeParameter>& free, Problem& p) {
  const ParameterTable& table = model.parameters();
  for (const auto& f : free) {
    const ParameterInfo& info = table.at(f.name, "tune --free");
    const std::string& key = info.key;
    for (const auto& existing : p.params)
      require(existing.key != key, fmt::format("parameter '{}' is freed twice", key));
    const double current = model.get(key);
    auto [lo, hi] = vessel_added_mass_bounds(model, key).value_or(table.tune_bounds(info, current));
    if (f.lower) lo = *f.lower;
    if (f.upper) hi = *f.upper;
    require(std::isfinite(lo) && std::isfinite(hi),
            fmt::format("bounds of '{}' must be finite, got [{}, {}]", key, lo, hi));
    require(lo <= hi, fmt::format("bounds of '{}': lower {} > upper {}", key, lo, hi));
    p.params.push_back(Param{key, lo, hi, std::clamp(current, lo, hi), lo == hi});
    if (lo != hi) p.free_index.push_back(p.params.size() - 1);
  }
}

bool weight_ok(double w) {
  return std::isfinite(w) && w >= 0.0;
}

void add_builtin_terms(const Model& model, const TuneTargets& targets,
                       const CriticalSpeedOptions& cso, Problem& p) {
  if (const auto& t = targets.critical_speed) {
    require(
        std::isfinite(t->u_crit) && t->u_crit > cso.u_min && t->u_crit < cso.u_max,
        fmt::format("target critical speed must be inside the search range ({}, {}) m/s, got {}",
                    cso.u_min, cso.u_max, t->u_crit));
    require(weight_ok(t->weight),
            fmt::format("critical-speed weight must be >= 0, got {}", t->weight));
    p.terms.push_back({"critical_speed", t->u_crit, t->u_crit, t->weight, Term::kCriticalSpeed});
  }
  if (const auto& t = targets.growth_rate) {
    require(std::isfinite(t->sigma) && t->sigma > 0.0,
            fmt::format("target growth rate must be > 0 1/s, got {}", t->sigma));
    require(std::isfinite(t->u0) && t->u0 > 0.0,
            fmt::format("growth-rate speed must be > 0 m/s, got {}", t->u0));
    require(weight_ok(t->weight),
            fmt::format("growth-rate weight must be >= 0, got {}", t->weight));
    p.terms.push_back({"growth_rate", t->sigma, t->sigma, t->weight, Term::kGrowthRate});
  }
  if (const auto& t = targets.pivot) {
    require(std::isfinite(t->x_p) && t->x_p != 0.0,
            fmt::format("target pivot point must be finite and non-zero m, got {}", t->x_p));
    require(std::isfinite(t->u) && t->u > 0.0,
            fmt::format("pivot-point surge speed must be > 0 m/s, got {}", t->u));
    require(std::isfinite(t->r) && t->r != 0.0,
            fmt::format("pivot-point yaw rate must be finite and non-zero rad/s, got {}", t->r));
    require(weight_ok(t->weight),
            fmt::format("pivot-point weight must be >= 0, got {}", t->weight));
    require(dynamic_cast<const Vessel*>(&model) != nullptr,
            fmt::format("target pivot point: the steady turn needs a matrix vessel (idealized or "
                        "general), not a {} model",
                        model.form()));
    p.terms.push_back({"pivot", t->x_p, std::abs(t->x_p), t->weight, Term::kPivot});
  }
}

// Targets (weights ≥ 0, at least one > 0).
void make_terms(const Model& model, const TuneTargets& targets, const TuneOptions& options,
                Problem& p) {
  add_builtin_terms(model, targets, options.critical_speed, p);
  const bool vessel = dynamic_cast<const Vessel*>(&model) != nullptr;
  for (std::size_t i = 0; i < targets.custom.size(); ++i) {
    const auto& t = targets.custom[i];
    require(t.evaluate_model || (t.evaluate && vessel),
            fmt::format("custom target '{}' has no evaluate{}", t.name,
                        t.evaluate ? "_model (evaluate takes a matrix vessel)" : ""));
    require(std::isfinite(t.value), fmt::format("custom target '{}' must be finite", t.name));
    require(std::isfinite(t.scale) && t.scale > 0.0,
            fmt::format("custom target '{}': scale must be > 0, got {}", t.name, t.scale));
    require(weight_ok(t.weight), fmt::format("custom target '{}': weight must be >= 0", t.name));
    p.terms.push_back({t.name, t.value, t.scale, t.weight, Term::kCustom, i});
  }
  require(std::any_of(p.terms.begin(), p.terms.end(), [](const Term& t) { return t.weight > 0.0; }),
          "tune: every target has weight 0");
}

// Runs NLopt over the normalised free parameters (or evaluates once when every one is fixed).
nlopt_result run_optimizer(const Problem& p, Context& c, std::string& message) {
  const TuneOptions& options = p.options;
  const std::size_t n = p.free_index.size();
  if (n == 0) {
    message = "every parameter is fixed (lower == upper): nothing to optimise";
    return objective(0, nullptr, nullptr, &c) < 0.0 ? NLOPT_FAILURE : NLOPT_SUCCESS;
  }
  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter> opt(
      nlopt_create(info(options.algorithm).nlopt, static_cast<unsigned>(n)));
  require(opt != nullptr, "tune: NLopt could not create the optimiser");
  c.opt = opt.get();
  std::vector<double> lb(n, 0.0), ub(n, 1.0), step(n, options.initial_step), z(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto& prm = p.params[p.free_index[j]];
    z[j] = (prm.initial - prm.lo) / (prm.hi - prm.lo);
  }
  nlopt_set_lower_bounds(opt.get(), lb.data());
  nlopt_set_upper_bounds(opt.get(), ub.data());
  nlopt_set_min_objective(opt.get(), objective, &c);
  nlopt_set_xtol_rel(opt.get(), options.x_tol_rel);
  nlopt_set_xtol_abs1(opt.get(), options.x_tol_rel);  // z near 0: relative alone never stops
  nlopt_set_ftol_abs(opt.get(), options.f_tol_abs);
  nlopt_set_stopval(opt.get(), options.f_stop);
  nlopt_set_maxeval(opt.get(), options.max_evaluations);
  if (!is_gradient_based(options.algorithm)) nlopt_set_initial_step(opt.get(), step.data());
  if (options.algorithm == TuneAlgorithm::kLbfgs || options.algorithm == TuneAlgorithm::kSlsqp)
    nlopt_set_vector_storage(opt.get(), 10);
  double f_min = 0.0;
  return nlopt_optimize(opt.get(), z.data(), &f_min);
}

void fill_parameters(const Problem& p, const std::vector<double>& values, TuneResult& result) {
  for (std::size_t i = 0; i < p.params.size(); ++i) {
    const auto& prm = p.params[i];
    TunedParameter t{prm.key, prm.initial, values[i], prm.lo, prm.hi, false, prm.fixed};
    const double width = prm.hi - prm.lo;
    t.at_bound =
        !prm.fixed && (values[i] - prm.lo <= 1e-9 * width || prm.hi - values[i] <= 1e-9 * width);
    result.parameters.push_back(t);
  }
}

// The targets at the returned point; true when every weighted target is met.
bool fill_targets(const Problem& p, const PointEval& final_eval, TuneResult& result) {
  bool all_met = final_eval.feasible;
  for (std::size_t i = 0; i < p.terms.size(); ++i) {
    TargetResult tr;
    tr.name = p.terms[i].name;
    tr.target = p.terms[i].target;
    tr.weight = p.terms[i].weight;
    if (final_eval.feasible) {
      tr.achieved = final_eval.achieved[i];
      tr.residual = final_eval.residual[i];
      tr.note = final_eval.notes[i];
      tr.met = std::abs(tr.residual) <= p.options.target_tol;
    } else {
      tr.achieved = kNaN;
      tr.residual = kNaN;
    }
    // A zero-weight target is reported but does not decide success.
    if (tr.weight > 0.0 && !tr.met) all_met = false;
    result.targets.push_back(tr);
  }
  result.objective = final_eval.feasible ? final_eval.f : kNaN;
  return all_met;
}

// "NAME closest X (target T) with KEY at its upper bound V" for the missed targets.
std::string missed_targets(const TuneResult& result, const Context& c) {
  std::string out;
  for (const auto& t : result.targets) {
    if (t.met || t.weight == 0.0) continue;
    if (!out.empty()) out += "; ";
    out += fmt::format("{} closest {} (target {})", t.name, t.achieved, t.target);
  }
  std::string bounds;
  for (const auto& prm : result.parameters)
    if (prm.at_bound)
      bounds += fmt::format("{}{} at its {} bound {}", bounds.empty() ? "" : ", ", prm.key,
                            prm.value <= prm.lower ? "lower" : "upper", prm.value);
  if (!bounds.empty()) out += " with " + bounds;
  if (bounds.empty() && c.infeasible > 0)
    out += fmt::format(" at the edge of the physical region ({} of {} evaluations infeasible: {})",
                       c.infeasible, c.evaluations, c.last_infeasible);
  return out;
}

void set_status(const Context& c, nlopt_result code, bool feasible, bool have_best, bool all_met,
                const std::string& final_error, const std::string& infeasible_reason,
                TuneResult& result) {
  if (c.failure) {
    result.status = TuneStatus::kObjectiveFailed;
    result.message = "objective failed: " + *c.failure;
  } else if (!feasible && !have_best) {
    result.status = TuneStatus::kNotReachable;
    result.message = final_error.empty() ? "no feasible point found: " + infeasible_reason
                                         : "final point could not be evaluated: " + final_error;
  } else if (all_met) {
    result.status = TuneStatus::kTargetsMet;
  } else if (code == NLOPT_MAXEVAL_REACHED || code == NLOPT_MAXTIME_REACHED) {
    result.status = TuneStatus::kMaxEvaluations;
    result.message = "evaluation budget exhausted: " + missed_targets(result, c);
  } else if (code == NLOPT_FAILURE || code == NLOPT_INVALID_ARGS || code == NLOPT_OUT_OF_MEMORY) {
    result.status = TuneStatus::kOptimizerFailure;
    result.message =
        fmt::format("NLopt {}; best point: {}", nlopt_name(code), missed_targets(result, c));
  } else {
    result.status = TuneStatus::kNotReachable;  // the closest point is reported
    result.message = "target not reachable within the bounds: " + missed_targets(result, c);
  }
  if (result.status == TuneStatus::kTargetsMet && code == NLOPT_ROUNDOFF_LIMITED)
    result.message = "NLopt stopped roundoff-limited; the point meets the targets";
}

// The tuned model (null if the point is not a valid model) and, for a matrix vessel, its spec
// (always set, even at an invalid point, as the closest point reached).
void set_tuned_model(const Problem& p, const std::vector<double>& values, TuneResult& result) {
  if (const auto* v = dynamic_cast<const Vessel*>(p.base)) {
    result.spec = v->spec();
    for (std::size_t i = 0; i < p.params.size(); ++i)
      set_parameter(result.spec, p.params[i].key, values[i]);
  }
  try {
    result.model = model_at(p, values);
  } catch (const InvalidInput&) {
    result.model.reset();
  }
}

}  // namespace

std::string TuneResult::brief_report() const {
  std::string out = fmt::format("tune ({}): {} after {} evaluations (NLopt {}), objective {:.3e}",
                                algorithm, to_string(status), evaluations, nlopt_result, objective);
  for (const auto& t : targets)
    out += fmt::format("; {} = {} (target {}, residual {:.2e}{})", t.name, t.achieved, t.target,
                       t.residual, t.met ? "" : ", missed");
  for (const auto& prm : parameters)
    out += fmt::format("; {} = {}{}", prm.key, prm.value,
                       prm.fixed ? " (fixed)" : (prm.at_bound ? " (at bound)" : ""));
  if (!message.empty()) out += ". " + message;
  return out;
}

TuneResult tune(const VesselSpec& spec, const std::vector<FreeParameter>& free,
                const TuneTargets& targets, const TuneOptions& options) {
  std::string why;
  require(options.is_valid(&why), "tune options: " + why);
  require(!free.empty(), "tune: no free parameter given (free at least one of a11, a22, a33)");
  require(!targets.empty(), "tune: no target given (critical speed, growth rate, pivot point)");
  return tune(Vessel(spec), free, targets, options);  // validates the starting spec
}

TuneResult tune(const Model& model, const std::vector<FreeParameter>& free,
                const TuneTargets& targets, const TuneOptions& options) {
  std::string why;
  require(options.is_valid(&why), "tune options: " + why);
  require(!free.empty(), "tune: no free parameter given (free at least one of a11, a22, a33)");
  require(!targets.empty(), "tune: no target given (critical speed, growth rate, pivot point)");
  Problem p;
  p.base = &model;
  p.options = options;
  p.targets = &targets;
  make_params(model, free, p);
  make_terms(model, targets, options, p);

  TuneResult result;
  result.algorithm = std::string(to_string(options.algorithm));
  Context c;
  c.problem = &p;
  const nlopt_result code = run_optimizer(p, c, result.message);
  result.nlopt_result = nlopt_name(code);
  result.evaluations = c.evaluations;
  result.model_evaluations = c.model_evaluations;
  result.infeasible_evaluations = c.infeasible;
  result.history = std::move(c.history);

  // The returned point: the best feasible evaluation seen (NLopt's x is the same for a normal
  // stop; after a failure this is still a point that was actually evaluated).
  const bool have_best = !c.best_values.empty();
  std::vector<double> values = have_best ? c.best_values : std::vector<double>{};
  if (!have_best)
    for (const auto& prm : p.params) values.push_back(prm.initial);
  fill_parameters(p, values, result);
  PointEval final_eval;
  std::string final_error;
  try {
    final_eval = evaluate(p, values);
  } catch (const std::exception& ex) {
    final_error = ex.what();
    final_eval.feasible = false;
  }
  set_tuned_model(p, values, result);
  const bool all_met = fill_targets(p, final_eval, result);
  set_status(c, code, final_eval.feasible, have_best, all_met, final_error,
             final_eval.infeasible_reason, result);
  return result;
}

}  // namespace shipstab::analysis
