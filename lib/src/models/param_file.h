// Flat parameter files shared by the table-driven model forms (abkowitz, mmg; lib-private).
//
// A model of such a form is a ParameterTable (every numeric key, dotted as in the file) plus
// the values in table order, the set of keys the file gave (the writer writes back exactly
// those, so file → model → file is bit for bit) and a few text keys (name, source, …).
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "../toml_util.h"
#include "shipstab/model/parameters.h"

namespace shipstab::forms {

struct ParamValues {
  std::vector<double> values;               ///< in the order of the table's entries
  std::vector<bool> present;                ///< the file (or with()) gave the key
  std::map<std::string, std::string> text;  ///< text keys: name, source, …
};

/// Index of a key (or alias) in the table; throws InvalidInput (unknown parameter) otherwise.
std::size_t param_index(const ParameterTable& table, std::string_view key);

/// Reads every leaf of the file: text keys (`text_keys`, always including form, name, source)
/// into `text`, numbers into the table's slots (domain-checked). Unknown keys, wrong types and
/// values outside the domain fail as "FILE:LINE: key 'KEY': …". `defaults` gives the value of
/// an absent key (same order as the table); keys listed in `required` must be present.
ParamValues read_param_file(const toml::table& file, const toml_util::Reporter& rep,
                            const ParameterTable& table, const std::vector<double>& defaults,
                            const std::vector<std::string>& required,
                            const std::vector<std::string>& text_keys);

/// Line of a key in the file (1 if absent), for errors found after reading (e.g. M singular).
std::size_t line_of_key(const toml::table& file, std::string_view dotted_key);

/// Writes form, name, source, the other text keys, then the present numbers: top-level keys
/// first, then one [section] per first key component in table order (the rest of the dotted
/// key inside it). Numbers in the shortest round-trip form.
std::string write_param_file(std::string_view form, const ParameterTable& table,
                             const ParamValues& values, const std::vector<std::string>& text_keys,
                             std::string_view header_comment = {});

}  // namespace shipstab::forms
