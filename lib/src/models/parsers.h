// Parsers of the table-driven model forms (lib-private; rows of registry.cpp's kForms).
#pragma once

#include "../forms.h"

namespace shipstab::forms {

std::unique_ptr<Model> parse_abkowitz(const toml::table& file, const toml_util::Reporter& rep);
std::unique_ptr<Model> parse_mmg(const toml::table& file, const toml_util::Reporter& rep);

}  // namespace shipstab::forms
