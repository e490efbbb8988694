// Small helpers shared by the figure builders (plots/src/*_figures.cpp, builders.cpp). Private.
#pragma once

#include <fmt/format.h>

#include <string>
#include <vector>

#include "shipstab/plots/figure.h"

namespace shipstab::plots::detail {

inline Series line(std::string title, Style style = Style::kSolid, int color = 0) {
  Series s;
  s.title = std::move(title);
  s.style = style;
  s.color = color;
  return s;
}

/// A number for a title or legend: 4 significant digits.
inline std::string g(double v) {
  return fmt::format("{:.4g}", v);
}

/// Splits points into runs of equal stability, each drawn solid (stable) or dashed (unstable),
/// consecutive runs joined; the first run of each kind carries its legend title.
template <class Point, class IsStable, class XOf, class YOf>
void add_stability_runs(Panel& p, const std::vector<Point>& points, int color,
                        const std::string& stable_title, const std::string& unstable_title,
                        IsStable is_stable, XOf x_of, YOf y_of) {
  bool first_stable = true, first_unstable = true;
  std::size_t i = 0;
  while (i < points.size()) {
    const bool stable = is_stable(points[i]);
    Series s = line("", stable ? Style::kSolid : Style::kDashed, color);
    if (stable && first_stable) {
      s.title = stable_title;
      first_stable = false;
    } else if (!stable && first_unstable) {
      s.title = unstable_title;
      first_unstable = false;
    }
    if (i > 0) {  // connect to the previous run
      s.x.push_back(x_of(points[i - 1]));
      s.y.push_back(y_of(points[i - 1]));
    }
    for (; i < points.size() && is_stable(points[i]) == stable; ++i) {
      s.x.push_back(x_of(points[i]));
      s.y.push_back(y_of(points[i]));
    }
    p.series.push_back(std::move(s));
  }
}

}  // namespace shipstab::plots::detail
