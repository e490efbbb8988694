// libFuzzer target: the vessel and scenario loaders (lib/src/vessel_io.cpp).
//  - parse_vessel, parse_scenario and parse_model (every form) on arbitrary bytes: only
//  InvalidInput with a one-line,
//    non-empty message may escape;
//  - a vessel that parses is written with vessel_to_toml and must parse back to an equal spec
//    (bit-identical numbers, same strings, same form and drag law) and build a Vessel.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz_common.h"
#include "shipstab/model/registry.h"
#include "shipstab/vessel_io.h"

using namespace shipstab;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const VesselSpec spec = parse_vessel(text, "fuzz.toml");
    const std::string written = vessel_to_toml(spec);
    VesselSpec back;
    try {
      back = parse_vessel(written, "roundtrip.toml");
    } catch (const InvalidInput& e) {
      fuzz::finding("written vessel does not parse back", e.what());
    }
    std::string why;
    if (!fuzz::equal_specs(spec, back, &why)) fuzz::finding("round trip changed key", why);
    try {
      const Vessel vessel(spec);  // parse_vessel validated it: must not throw
      (void)vessel;
    } catch (const InvalidInput& e) {
      fuzz::finding("parsed vessel rejected by Vessel", e.what());
    }
  } catch (const InvalidInput& e) {
    fuzz::check_message("parse_vessel", e.what());
  } catch (const std::exception& e) {
    fuzz::finding("parse_vessel threw a non-InvalidInput exception", e.what());
  } catch (...) {
    fuzz::finding("parse_vessel threw a non-std exception", "");
  }

  try {
    const Scenario scenario = parse_scenario(text, "fuzz_scenario.toml");
    std::string why;
    if (!scenario.options.is_valid(&why)) fuzz::finding("parsed scenario has invalid options", why);
    scenario.input.force.validate();  // must not throw for a parsed scenario
    if (scenario.input.rudder) scenario.input.rudder->validate("rudder");
    if (scenario.input.propeller) scenario.input.propeller->validate("propeller");
  } catch (const InvalidInput& e) {
    fuzz::check_message("parse_scenario", e.what());
  } catch (const std::exception& e) {
    fuzz::finding("parse_scenario threw a non-InvalidInput exception", e.what());
  } catch (...) {
    fuzz::finding("parse_scenario threw a non-std exception", "");
  }
  // Every model form (abkowitz, mmg, …): file → model → file is a fixed point.
  try {
    const auto model = parse_model(text, "fuzz_model.toml");
    const std::string written = model->to_toml();
    try {
      const auto back = parse_model(written, "roundtrip_model.toml");
      if (back->to_toml() != written) fuzz::finding("model round trip changed the file", "");
    } catch (const InvalidInput& e) {
      fuzz::finding("written model does not parse back", e.what());
    }
  } catch (const InvalidInput& e) {
    fuzz::check_message("parse_model", e.what());
  } catch (const std::exception& e) {
    fuzz::finding("parse_model threw a non-InvalidInput exception", e.what());
  } catch (...) {
    fuzz::finding("parse_model threw a non-std exception", "");
  }
  return 0;
}
