#include "shipstab/types.h"

#include <fmt/format.h>

#include <cmath>

namespace shipstab {

std::string one_line(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto uc = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += ' ';
    else if (uc < 0x20 || uc == 0x7f)
      out += fmt::format("\\x{:02x}", uc);
    else
      out += c;
  }
  return out;
}

std::string InvalidInput::format(const InputLocation& where, std::string_view problem) {
  std::string out;
  if (!where.file.empty()) {
    out = fmt::format("{}:{}: ", where.file, where.line == 0 ? 1 : where.line);
    if (!where.key.empty()) out += fmt::format("key '{}': ", where.key);
  } else if (!where.flag.empty()) {
    out = where.key.empty() ? fmt::format("{}: ", where.flag)
                            : fmt::format("{} '{}': ", where.flag, where.key);
  } else if (!where.key.empty()) {
    out = fmt::format("parameter '{}' ", where.key);
  }
  return one_line(out + std::string(problem));
}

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
