// Figures of the report's maneuvering section (analysis/imo.h results): the turning circles with
// advance and tactical diameter marked, the 10°/10° zig-zag time series, and the spiral r(δ).
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <utility>

#include "builder_util.h"
#include "shipstab/plots/builders.h"

namespace shipstab::plots {

using detail::g;
using detail::line;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// A point of the track in the frame of the original course: advance along it (vertical axis),
// transfer across it (horizontal, positive to starboard), in ship lengths.
std::pair<double, double> course_frame(const analysis::ManeuverStart& st, const Vec3& p) {
  const double c = std::cos(st.course), s = std::sin(st.course);
  return {(-s * p(0) + c * p(1)) / st.length, (c * p(0) + s * p(1)) / st.length};
}

}  // namespace

Figure turning_circle_figure(const analysis::TurningResult& starboard,
                             const analysis::TurningResult& port) {
  Figure f;
  f.name = "turning_circles";
  f.title = fmt::format("Turning circles with {}° rudder, both sides (IMO MSC.137(76))",
                        g(std::abs(starboard.rudder) * kDeg));
  f.caption =
      "Track of midship from the point where the rudder is ordered, in ship lengths: transfer "
      "across the original course (positive to starboard) against the advance along it. "
      "Marked: the points of 90° heading change (advance, transfer) and of 180° (tactical "
      "diameter = their transfer); the values are in the table. IMO limits: advance ≤ 4.5 L, "
      "tactical diameter ≤ 5 L.";
  Panel p;
  p.title = "track [L]; circles: 90° and 180° heading change";
  p.x_label = "transfer [L] (to starboard +)";
  p.y_label = "advance [L]";
  p.equal_axes = true;
  int color = 1;
  for (const analysis::TurningResult* t : {&starboard, &port}) {
    Series s =
        line(fmt::format("{} turn", t->side > 0 ? "starboard" : "port"), Style::kSolid, color++);
    for (const Sample& smp : t->trajectory) {
      const auto [across, along] = course_frame(t->start, smp.p);
      s.x.push_back(across);
      s.y.push_back(along);
    }
    p.series.push_back(std::move(s));
    if (!t->usable()) continue;
    for (const auto& [pt, what] : {std::pair{t->at_90, "90°"}, std::pair{t->at_180, "180°"}})
      if (pt) {
        const auto [across, along] = course_frame(t->start, pt->p);
        p.markers.push_back(
            {across, along, fmt::format("{} {}", what, t->side > 0 ? "stbd" : "port")});
      }
  }
  p.legend_position = "outside right top";
  f.width = 1100;
  f.height = 700;
  f.panels.push_back(std::move(p));
  return f;
}

Figure zigzag_figure(const analysis::ZigzagResult& z) {
  Figure f;
  f.name = fmt::format("zigzag_{}_{}", std::lround(z.rudder * kDeg),
                       std::lround(z.heading_change * kDeg));
  f.title = fmt::format("{}°/{}° zig-zag, first rudder to {}", g(z.rudder * kDeg),
                        g(z.heading_change * kDeg), z.first_side > 0 ? "starboard" : "port");
  f.caption =
      "Heading change ψ − ψ0 and the actual rudder angle δ against time; the rudder is reversed "
      "where the heading change reaches the switching angle. Overshoots: the heading beyond "
      "±H at each extreme (r = 0).";
  Panel p;
  p.title = "ψ − ψ0 and δ [deg]";
  p.x_label = "t [s]";
  p.y_label = "[deg]";
  Series psi = line("heading change ψ − ψ0", Style::kSolid, 1);
  Series delta = line("rudder angle δ", Style::kDashed, 2);
  for (const Sample& s : z.trajectory) {
    psi.x.push_back(s.t);
    psi.y.push_back(s.p(2) * kDeg);
    delta.x.push_back(s.t);
    delta.y.push_back(s.delta * kDeg);
  }
  p.series.push_back(std::move(psi));
  p.series.push_back(std::move(delta));
  for (std::size_t k = 0; k < z.overshoot_at.size() && k < z.overshoots.size(); ++k)
    p.markers.push_back({z.overshoot_at[k].t, z.overshoot_at[k].p(2) * kDeg,
                         fmt::format("overshoot {}: {}°", k + 1, g(z.overshoots[k] * kDeg))});
  p.legend_position = "outside right top";
  f.width = 1150;
  f.panels.push_back(std::move(p));
  return f;
}

Figure spiral_figure(const analysis::SpiralResult& s) {
  Figure f;
  f.name = "spiral";
  f.title = "Spiral curve r(δ): continuation (stable solid, unstable dashed) and simulation";
  f.caption =
      "Steady yaw rate against rudder angle. Lines: the equilibria continued in δ (branch "
      "continuation; dashed where unstable: the middle branch only a reverse spiral can hold). "
      "Points: the direct (Dieudonné) spiral by simulation where it was run. A loop between two "
      "folds is the dynamic-instability hysteresis of MSC/Circ.1053.";
  Panel p;
  p.title = "r(δ)";
  p.x_label = "δ [deg]";
  p.y_label = "r [rad/s]";
  detail::add_stability_runs(
      p, s.continuation, 1, "continuation, stable", "continuation, unstable",
      [](const analysis::SpiralPoint& pt) { return pt.stable; },
      [](const analysis::SpiralPoint& pt) { return pt.delta * kDeg; },
      [](const analysis::SpiralPoint& pt) { return pt.r; });
  if (!s.simulated.empty()) {
    Series sim = line("direct spiral (simulation)", Style::kPoints, 3);
    for (const auto& pt : s.simulated) {
      sim.x.push_back(pt.delta * kDeg);
      sim.y.push_back(pt.r);
    }
    p.series.push_back(std::move(sim));
  }
  p.legend_position = "outside right top";
  f.width = 1150;
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace shipstab::plots
