// Loaders of the model forms beyond the matrix vessel (lib-private; registry.cpp dispatches).
// Each parses the whole file table and reports errors through the Reporter as
// "FILE:LINE: key 'KEY': …".
#pragma once

#include <memory>

#include "shipstab/model/model.h"
#include "toml_util.h"

namespace shipstab::forms {

using Parser = std::unique_ptr<Model> (*)(const toml::table& file, const toml_util::Reporter& rep);

struct FormEntry {
  std::string_view form;
  std::string_view description;
  Parser parse;  ///< nullptr: the matrix vessel (parse_vessel)
};

}  // namespace shipstab::forms
