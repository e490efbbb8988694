#include "shipstab/analysis/branch.h"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace shipstab::analysis {

std::string_view to_string(BranchMode mode) {
  return mode == BranchMode::kFixedSpeed ? "fixed_speed" : "fixed_thrust";
}

std::string_view to_string(BranchStatus s) {
  switch (s) {
    case BranchStatus::kCompleted:
      return "completed";
    case BranchStatus::kStartFailed:
      return "start_failed";
    case BranchStatus::kStepUnderflow:
      return "step_underflow";
    case BranchStatus::kMaxSteps:
      return "max_steps";
  }
  return "unknown";
}

bool BranchOptions::is_valid(std::string* why) const {
  std::string w;
  if (!std::isfinite(u)) w = "u must be finite";
  if (!std::isfinite(thrust)) w = "thrust must be finite";
  if (std::isnan(fr_min) || std::isnan(fr_max) || !(fr_min < fr_max))
    w = "fr_min must be less than fr_max";
  if (!(r_max > 0.0) || !std::isfinite(r_max)) w = "r_max must be > 0";
  if (!(min_step > 0.0 && min_step <= initial_step && initial_step <= max_step) ||
      !std::isfinite(max_step))
    w = "steps must satisfy 0 < min_step <= initial_step <= max_step";
  if (max_steps < 1) w = "max_steps must be >= 1";
  if (max_corrector_iterations < 1) w = "max_corrector_iterations must be >= 1";
  if (!(tolerance > 0.0)) w = "tolerance must be > 0";
  if (!(fold_tolerance > 0.0)) w = "fold_tolerance must be > 0";
  if (why) *why = w;
  return w.empty();
}

std::string BranchResult::brief_report() const {
  return fmt::format(
      "branch: {} after {} steps ({} rejected, {} corrector iterations), {} points, {} folds{}, "
      "max residual {:.3g}{}{}",
      to_string(status), steps, rejected_steps, corrector_iterations, points.size(), folds.size(),
      loop_width ? fmt::format(", loop width {:.6g} N m", *loop_width) : "", max_residual,
      message.empty() ? "" : ": ", message);
}

namespace {

using Vec4 = Eigen::Vector4d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat4 = Eigen::Matrix4d;
constexpr int kFr = 3;  // index of F_r in z (both modes)

// The augmented system in scaled variables w = z ./ zs.
class Family {
 public:
  Family(const Vessel& vessel, const BranchOptions& o, double u_ref) : vessel_(vessel), o_(o) {
    const double us = std::max(1.0, std::abs(u_ref));
    const Mat3& m = vessel.mass_matrix();
    const double rs = us / (4.0 * std::sqrt(m(2, 2) / m(0, 0)));
    fs_ << m(0, 0) * us * rs, m(0, 0) * us * rs, m(2, 2) * rs * rs;
    if (o.mode == BranchMode::kFixedSpeed)
      zs_ << us, rs, fs_(0), fs_(2);
    else
      zs_ << us, us, rs, fs_(2);
  }

  Vec3 nu(const Vec4& w) const {
    const Vec4 z = w.cwiseProduct(zs_);
    return o_.mode == BranchMode::kFixedSpeed ? Vec3(o_.u, z(0), z(1)) : Vec3(z(0), z(1), z(2));
  }
  Vec3 force(const Vec4& w) const {
    const Vec4 z = w.cwiseProduct(zs_);
    return o_.mode == BranchMode::kFixedSpeed ? Vec3(z(2), 0.0, z(3)) : Vec3(o_.thrust, 0.0, z(3));
  }
  double r(const Vec4& w) const { return nu(w)(2); }
  double fr(const Vec4& w) const { return w(kFr) * zs_(kFr); }
  Vec4 scaled(const Vec4& z) const { return z.cwiseQuotient(zs_); }

  Vec3 g(const Vec4& w) const {
    return (steady_force(vessel_, nu(w)) - force(w)).cwiseQuotient(fs_);
  }

  // G_w = diag(1/fs) [∂f/∂nu · ∂nu/∂z, −∂F/∂z] diag(zs), with ∂f/∂nu = −M ∂nu_dot/∂nu.
  Mat34 jacobian(const Vec4& w) const {
    OperatingPoint op;
    op.nu = nu(w);
    op.force = force(w);
    const Mat3 jf = -vessel_.mass_matrix() * velocity_jacobian(vessel_, Current{}, op);
    Mat34 j = Mat34::Zero();
    if (o_.mode == BranchMode::kFixedSpeed) {
      j.col(0) = jf.col(1);
      j.col(1) = jf.col(2);
      j(0, 2) = -1.0;
    } else {
      j.leftCols<3>() = jf;
    }
    j(2, 3) = -1.0;
    return fs_.cwiseInverse().asDiagonal() * j * zs_.asDiagonal();
  }

  // Unit tangent oriented by `previous` (tᵀ previous > 0).
  std::optional<Vec4> tangent(const Vec4& w, const Vec4& previous) const {
    Mat4 a;
    a.topRows<3>() = jacobian(w);
    a.row(3) = previous.transpose();
    const Eigen::FullPivLU<Mat4> lu(a);
    if (!lu.isInvertible()) return std::nullopt;
    Vec4 t = lu.solve(Vec4(0.0, 0.0, 0.0, 1.0));
    if (!t.allFinite() || t.norm() == 0.0) return std::nullopt;
    t.normalize();
    if (t.dot(previous) < 0.0) t = -t;
    return t;
  }

  // Newton on [G(w); cᵀ w − c0] = 0 from w. Returns iterations, or nullopt on failure.
  std::optional<int> correct(Vec4& w, const Vec4& c, double c0) const {
    for (int it = 0; it <= o_.max_corrector_iterations; ++it) {
      const Vec3 gw = g(w);
      const double h = c.dot(w) - c0;
      if (!gw.allFinite()) return std::nullopt;
      if (gw.lpNorm<Eigen::Infinity>() <= o_.tolerance && std::abs(h) <= 1e-13 * (1.0 + w.norm()))
        return it;
      if (it == o_.max_corrector_iterations) break;
      Mat4 a;
      a.topRows<3>() = jacobian(w);
      a.row(3) = c.transpose();
      const Eigen::FullPivLU<Mat4> lu(a);
      if (!lu.isInvertible()) return std::nullopt;
      Vec4 rhs;
      rhs << -gw, -h;
      const Vec4 dw = lu.solve(rhs);
      if (!dw.allFinite()) return std::nullopt;
      w += dw;
      // Converged to round-off: the residual may not reach the tolerance exactly.
      if (dw.norm() <= 1e-15 * (1.0 + w.norm())) {
        const Vec3 g_end = g(w);
        return g_end.lpNorm<Eigen::Infinity>() <= 1e3 * o_.tolerance ? std::optional<int>(it + 1)
                                                                     : std::nullopt;
      }
    }
    return std::nullopt;
  }

  bool in_bounds(const Vec4& w) const {
    const double f = fr(w);
    return std::abs(r(w)) <= o_.r_max && f >= o_.fr_min && f <= o_.fr_max;
  }

 private:
  const Vessel& vessel_;
  const BranchOptions& o_;
  Vec3 fs_;
  Vec4 zs_;
};

Stability relevant_stability(const Equilibrium& e, BranchMode mode) {
  return mode == BranchMode::kFixedSpeed ? e.stability_sway_yaw : e.stability;
}

struct Direction {
  std::vector<BranchPoint> points;
  std::vector<Fold> folds;
  BranchStatus status{BranchStatus::kCompleted};
  std::string message;
};

}  // namespace

BranchResult continue_branch(const Vessel& vessel, const Current& current,
                             const BranchOptions& options) {
  if (!std::isfinite(current.speed) || current.speed != 0.0)
    throw InvalidInput(fmt::format(
        "current: steady-turn branches need no current (the body-frame current rotates in a "
        "turn), got speed {} m/s",
        current.speed));
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("branch options: " + why);

  BranchResult result;
  // Start: straight motion r = 0 (F_v = 0; F_r follows, zero for a symmetric vessel).
  double u_ref = options.u;
  if (options.mode == BranchMode::kFixedThrust) {
    const auto u0 = straight_speed(vessel, options.thrust);
    if (!u0) {
      result.status = BranchStatus::kStartFailed;
      result.message =
          fmt::format("no straight-motion speed found for thrust {} N", options.thrust);
      return result;
    }
    u_ref = *u0;
  }
  const Family fam(vessel, options, u_ref);
  const auto start = steady_turn(vessel, current, u_ref, 0.0);
  if (!start.usable()) {
    result.status = BranchStatus::kStartFailed;
    result.message = "straight-motion start: " + start.brief_report();
    return result;
  }
  const Vec3& nu0 = start.equilibrium.nu;
  const Vec3& f0 = start.equilibrium.force;
  Vec4 z0 = options.mode == BranchMode::kFixedSpeed ? Vec4(nu0(1), nu0(2), f0(0), f0(2))
                                                    : Vec4(nu0(0), nu0(1), nu0(2), f0(2));
  Vec4 w0 = fam.scaled(z0);
  const Vec4 e_r = options.mode == BranchMode::kFixedSpeed ? Vec4(0, 1, 0, 0) : Vec4(0, 0, 1, 0);
  // Pin r = 0 and correct (exact already for the idealized ship; needed when F_u is fixed).
  const auto it0 = fam.correct(w0, e_r, 0.0);
  const auto t0 = fam.tangent(w0, e_r);
  if (!it0 || !t0) {
    result.status = BranchStatus::kStartFailed;
    result.message = "straight-motion start: corrector or tangent failed";
    return result;
  }
  if (!fam.in_bounds(w0)) {
    result.status = BranchStatus::kStartFailed;
    result.message = fmt::format("straight-motion start has F_r = {} N m outside [{}, {}]",
                                 fam.fr(w0), options.fr_min, options.fr_max);
    return result;
  }

  auto make_point = [&](const Vec4& w, const Vec4& t, double s, int iterations) {
    BranchPoint p;
    p.s = s;
    p.equilibrium = make_equilibrium(vessel, fam.nu(w), fam.force(w));
    p.tangent_fr = t(kFr);
    p.corrector_iterations = iterations;
    return p;
  };

  auto run = [&](double sign) {
    Direction d;
    Vec4 w = w0, t = sign * *t0;
    double s = 0.0, h = options.initial_step;
    int accepted = 0;
    BranchPoint previous = make_point(w0, t, 0.0, *it0);
    while (true) {
      if (accepted >= options.max_steps) {
        d.status = BranchStatus::kMaxSteps;
        d.message = fmt::format("max_steps {} reached at s = {}", options.max_steps, s);
        break;
      }
      Vec4 wn = w + h * t;
      const auto its = fam.correct(wn, t, t.dot(w) + h);
      std::optional<Vec4> tn;
      if (its) tn = fam.tangent(wn, t);
      if (!its || !tn || tn->dot(t) < 0.9) {
        ++result.rejected_steps;
        h *= 0.5;
        if (h < options.min_step) {
          d.status = BranchStatus::kStepUnderflow;
          d.message = fmt::format("corrector failed down to step {} at s = {}, r = {} rad/s",
                                  options.min_step, s, fam.r(w));
          break;
        }
        continue;
      }
      result.corrector_iterations += *its;
      if (!fam.in_bounds(wn)) break;  // reached the F_r or r bound
      ++accepted;
      ++result.steps;
      const double s_new = s + sign * h;
      BranchPoint p = make_point(wn, *tn, s_new, *its);
      // Fold: the F_r component of the tangent changes sign between w and wn.
      if ((t(kFr) > 0.0) != ((*tn)(kFr) > 0.0)) {
        Fold fold;
        double a = 0.0, b = h, fa = t(kFr), fb = (*tn)(kFr);
        int side = 0;
        Vec4 wf = wn;
        Vec4 tf = *tn;
        for (int k = 0; k < 100; ++k) {
          const double sigma = (a * fb - b * fa) / (fb - fa);
          Vec4 wc = w + sigma * t;
          const auto ok = fam.correct(wc, t, t.dot(w) + sigma);
          const auto tc = ok ? fam.tangent(wc, t) : std::nullopt;
          ++fold.iterations;
          if (!tc) break;
          wf = wc;
          tf = *tc;
          fold.s = s + sign * sigma;
          const double fc = (*tc)(kFr);
          if (std::abs(fc) <= options.fold_tolerance) {
            fold.located = true;
            break;
          }
          if ((fc > 0.0) == (fa > 0.0)) {
            a = sigma, fa = fc;
            if (side == -1) fb *= 0.5;  // Illinois
            side = -1;
          } else {
            b = sigma, fb = fc;
            if (side == 1) fa *= 0.5;
            side = 1;
          }
          if (b - a <= 1e-15 * h) {
            fold.located = std::abs(fc) <= 1e3 * options.fold_tolerance;
            break;
          }
        }
        fold.equilibrium = make_equilibrium(vessel, fam.nu(wf), fam.force(wf));
        fold.tangent_fr = std::abs(tf(kFr));
        fold.before = relevant_stability(previous.equilibrium, options.mode);
        fold.after = relevant_stability(p.equilibrium, options.mode);
        d.folds.push_back(fold);
      }
      d.points.push_back(p);
      previous = p;
      if (*its <= 3) h = std::min(1.5 * h, options.max_step);
      w = wn;
      t = *tn;
      s = s_new;
    }
    return d;
  };

  const Direction plus = run(1.0);
  const Direction minus = run(-1.0);
  for (auto it = minus.points.rbegin(); it != minus.points.rend(); ++it)
    result.points.push_back(*it);
  result.points.push_back(make_point(w0, *t0, 0.0, *it0));
  result.points.insert(result.points.end(), plus.points.begin(), plus.points.end());
  for (auto it = minus.folds.rbegin(); it != minus.folds.rend(); ++it) {
    Fold f = *it;
    std::swap(f.before, f.after);  // "before" in increasing s
    result.folds.push_back(f);
  }
  result.folds.insert(result.folds.end(), plus.folds.begin(), plus.folds.end());
  for (const auto& p : result.points)
    result.max_residual = std::max(result.max_residual, p.equilibrium.residual);
  if (result.folds.size() == 2)
    result.loop_width =
        std::abs(result.folds[0].equilibrium.force(2) - result.folds[1].equilibrium.force(2));
  result.status = plus.status != BranchStatus::kCompleted ? plus.status : minus.status;
  if (!plus.message.empty()) result.message = "r > 0 side: " + plus.message;
  if (!minus.message.empty())
    result.message +=
        (result.message.empty() ? "" : "; ") + std::string("r < 0 side: ") + minus.message;
  return result;
}

}  // namespace shipstab::analysis
