// Vessel files of every model form: `form = "idealized" | "general" | "abkowitz" | "mmg"`.
#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "shipstab/model/model.h"

namespace shipstab {

struct FormInfo {
  std::string_view form;         ///< the value of the file's `form` key
  std::string_view description;  ///< one line
};
/// The forms the loader knows.
std::span<const FormInfo> model_forms();

/// Parses a vessel file of any form. Throws InvalidInput with "ORIGIN:LINE: key 'KEY': …".
std::unique_ptr<Model> parse_model(std::string_view toml_text, const std::string& origin);
std::unique_ptr<Model> load_model(const std::filesystem::path& file);

/// Applies `--set KEY=VALUE` (the keys of the model's parameter table, or a text key such as
/// `name`); throws InvalidInput("--set 'TEXT': …").
std::unique_ptr<Model> apply_model_override(const Model& model, std::string_view assignment);

}  // namespace shipstab
