#include "shipstab/types.h"

#include <fmt/format.h>

#include <cmath>

namespace shipstab {

void require_finite(double value, const std::string& what) {
  if (!std::isfinite(value))
    throw InvalidInput(fmt::format("{} must be finite, got {}", what, value));
}

void require_finite(const Vec3& value, const std::string& what) {
  if (!value.allFinite()) {
    throw InvalidInput(
        fmt::format("{} must be finite, got ({}, {}, {})", what, value(0), value(1), value(2)));
  }
}

}  // namespace shipstab
