// `shipstab vessels`: the shipped vessel files with name, form and source. The folder is the
// source tree's data/vessels when the build tree's compile definition SHIPSTAB_DATA_DIR exists
// on this machine, else the installed share/shipstab/vessels next to the binary's prefix
// (SHIPSTAB_INSTALL_DATA_DIR); the first that exists is listed (--dir overrides both).
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "shipstab/model/registry.h"

namespace shipstab::cli {

namespace {

namespace fs = std::filesystem;

struct VesselsArgs {
  OutputOptions output{};
  std::string dir{};
};

fs::path vessel_dir(const std::string& override_dir) {
  if (!override_dir.empty()) {
    if (!fs::is_directory(override_dir))
      throw UsageError(fmt::format("--dir '{}' is not a folder", override_dir));
    return override_dir;
  }
  for (const char* candidate : {SHIPSTAB_DATA_DIR, SHIPSTAB_INSTALL_DATA_DIR})
    if (std::error_code ec; fs::is_directory(candidate, ec)) return candidate;
  throw InvalidInput(fmt::format("vessels: neither {} nor {} exists", SHIPSTAB_DATA_DIR,
                                 SHIPSTAB_INSTALL_DATA_DIR));
}

void run(const VesselsArgs& a) {
  a.output.target().check({});
  const fs::path dir = vessel_dir(a.dir);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  std::string text = fmt::format("vessel files in {}:\n", dir.string());
  for (const auto& f : files) {
    const std::unique_ptr<Model> m = load_model(f);  // a broken shipped file is an error
    list.push_back({{"file", f.filename().string()},
                    {"name", m->name()},
                    {"form", std::string(m->form())},
                    {"source", m->source()}});
    text += fmt::format("  {:<26} {:<10} {}\n      source: {}\n", f.filename().string(), m->form(),
                        m->name(), m->source());
  }
  if (a.output.json) {
    nlohmann::ordered_json j;
    j["dir"] = dir.string();
    j["vessels"] = list;
    write_output(a.output, j.dump(2) + "\n");
  } else {
    write_output(a.output, text);
  }
}

}  // namespace

void register_vessels(CLI::App& app) {
  auto args = std::make_shared<VesselsArgs>();
  auto* verb = app.add_subcommand("vessels", "List the shipped vessel files");
  verb->footer(
      "List the shipped vessel files (data/vessels in the build "
      "tree, else the installed share/shipstab/vessels)"
      "\n\nExample:\n  shipstab vessels");
  add_output_options(*verb, args->output);
  verb->add_option("--dir", args->dir, "List this folder instead");
  verb->callback([args] { run(*args); });
}

}  // namespace shipstab::cli
