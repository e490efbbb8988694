// Loading any model for a verb (`--vessel FILE --set KEY=VALUE`, every form), and named inputs
// on the command line (`--input NAME=VALUE`, repeatable; VALUE in the input's SI unit, radians
// for delta; `NAME_deg=VALUE` in degrees for angles, e.g. `--input delta_deg=10`).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cli_common.h"
#include "shipstab/model/model.h"

namespace shipstab::cli {

/// Loads the file (any form; default: the built-in idealized ship) and applies the overrides.
std::unique_ptr<Model> resolve_model(const VesselOptions& options);

/// Registers `--input NAME=VALUE` (repeatable) on a verb.
void add_input_option(CLI::App& verb, std::vector<std::string>& inputs, std::string_view help);

/// Applies `NAME=VALUE` assignments to `base`: throws UsageError naming `flag` for a malformed
/// assignment or number, InvalidInput for a name the model does not have (with its inputs).
/// Returns the indices that were set, in order.
std::vector<int> apply_inputs(const Model& model, const std::vector<std::string>& assignments,
                              std::string_view flag, InputVec& base);

}  // namespace shipstab::cli
