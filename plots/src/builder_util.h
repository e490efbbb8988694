// Small helpers shared by the figure builders (plots/src/*_figures.cpp, builders.cpp). Private.
#pragma once

#include <fmt/format.h>

#include <string>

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

}  // namespace shipstab::plots::detail
