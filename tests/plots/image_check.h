// Checks of rendered files shared by the plots and report tests: PNG signature and IHDR size,
// SVG well-formedness (start and closing tag); and a fresh temporary folder per test.
#pragma once

#include <unistd.h>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

namespace shipstab::test {

/// An empty folder TMPDIR/shipstab_PREFIX_NAME_PID (removed first if it exists).
inline std::filesystem::path fresh_test_dir(std::string_view prefix, std::string_view name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("shipstab_" + std::string(prefix) + "_" + std::string(name) +
                                   "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct PngInfo {
  bool signature_ok{false};
  std::uint32_t width{0}, height{0};
  std::uintmax_t bytes{0};
};

/// Reads the 8-byte signature and the IHDR chunk (big-endian width and height at bytes 16..23).
inline PngInfo png_info(const std::filesystem::path& p) {
  PngInfo info;
  const std::string s = read_all(p);
  info.bytes = s.size();
  static const std::array<unsigned char, 8> sig{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (s.size() < 24) return info;
  info.signature_ok = true;
  for (std::size_t i = 0; i < 8; ++i)
    if (static_cast<unsigned char>(s[i]) != sig[i]) info.signature_ok = false;
  if (s.compare(12, 4, "IHDR") != 0) info.signature_ok = false;
  auto be32 = [&](std::size_t o) {
    return (std::uint32_t(static_cast<unsigned char>(s[o])) << 24) |
           (std::uint32_t(static_cast<unsigned char>(s[o + 1])) << 16) |
           (std::uint32_t(static_cast<unsigned char>(s[o + 2])) << 8) |
           std::uint32_t(static_cast<unsigned char>(s[o + 3]));
  };
  info.width = be32(16);
  info.height = be32(20);
  return info;
}

/// "XML-ish": starts with <?xml or <svg and contains </svg>.
inline bool svg_ok(const std::filesystem::path& p) {
  const std::string s = read_all(p);
  return (s.rfind("<?xml", 0) == 0 || s.rfind("<svg", 0) == 0) &&
         s.find("</svg>") != std::string::npos;
}

}  // namespace shipstab::test
