// libFuzzer target: the --set parser (lib/src/vessel.cpp: apply_override, set_parameter_text).
// The input is split at NUL bytes into assignments "KEY=VALUE" (so keys and values may hold any
// other byte, newlines included). Byte 0 selects the base spec: even → the idealized ship, odd →
// the coupled general ship. Each assignment is applied in order:
//  - only InvalidInput with a one-line, non-empty message may escape;
//  - after the overrides, Vessel(spec) either builds or throws InvalidInput;
//  - a spec Vessel accepts is written with vessel_to_toml; parsing it back may refuse it with
//    InvalidInput (the loader's "absurd" limits are stricter than Vessel's), but if it parses it
//    must be equal to the spec.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz_common.h"
#include "shipstab/vessel_io.h"

using namespace shipstab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  VesselSpec spec = (data[0] & 1) ? samples::coupled_ship() : samples::idealized_ship();
  std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  bool all_applied = true;
  while (true) {
    const auto nul = rest.find('\0');
    const std::string_view assignment = rest.substr(0, nul);
    try {
      apply_override(spec, assignment);
    } catch (const InvalidInput& e) {
      fuzz::check_message("apply_override", e.what());
      all_applied = false;
    } catch (const std::exception& e) {
      fuzz::finding("apply_override threw a non-InvalidInput exception", e.what());
    } catch (...) {
      fuzz::finding("apply_override threw a non-std exception", "");
    }
    if (nul == std::string_view::npos) break;
    rest.remove_prefix(nul + 1);
  }
  (void)all_applied;

  try {
    const Vessel vessel(spec);
    (void)vessel;
  } catch (const InvalidInput& e) {
    fuzz::check_message("Vessel", e.what());
    return 0;
  } catch (const std::exception& e) {
    fuzz::finding("Vessel threw a non-InvalidInput exception", e.what());
  }

  std::string written;
  try {
    written = vessel_to_toml(spec);
  } catch (const std::exception& e) {
    fuzz::finding("vessel_to_toml threw", e.what());
  }
  try {
    const VesselSpec back = parse_vessel(written, "roundtrip.toml");
    std::string why;
    if (!fuzz::equal_specs(spec, back, &why)) fuzz::finding("round trip changed key", why);
  } catch (const InvalidInput& e) {
    fuzz::check_message("parse_vessel(round trip)", e.what());
  } catch (const std::exception& e) {
    fuzz::finding("parse_vessel(round trip) threw a non-InvalidInput exception", e.what());
  }
  return 0;
}
