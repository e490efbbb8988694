#include "shipstab/plots/figure.h"

#include <fmt/format.h>

namespace shipstab::plots {

bool Figure::is_valid(std::string* why) const {
  auto fail = [why](std::string text) {
    if (why != nullptr) *why = std::move(text);
    return false;
  };
  if (name.empty()) return fail("figure name is empty");
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return fail(fmt::format("figure name '{}': only letters, digits, '_' and '-'", name));
  }
  if (panels.empty()) return fail(fmt::format("figure '{}' has no panels", name));
  if (columns < 1) return fail(fmt::format("figure '{}': columns must be >= 1", name));
  if (width <= 100 || height <= 100)
    return fail(fmt::format("figure '{}': size {}x{} must exceed 100x100 px", name, width, height));
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& panel = panels[p];
    for (std::size_t s = 0; s < panel.series.size(); ++s)
      if (panel.series[s].x.size() != panel.series[s].y.size())
        return fail(fmt::format("figure '{}' panel {} series {} ('{}'): {} x values, {} y values",
                                name, p, s, panel.series[s].title, panel.series[s].x.size(),
                                panel.series[s].y.size()));
    if (panel.map) {
      const MapData& m = *panel.map;
      if (m.x.size() < 2 || m.y.size() < 2 || m.z.size() != m.x.size() * m.y.size())
        return fail(fmt::format("figure '{}' panel {}: map needs >= 2x2 grid and z of size nx*ny",
                                name, p));
    }
  }
  return true;
}

}  // namespace shipstab::plots
