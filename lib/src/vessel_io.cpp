// Placeholder until the TOML loader lands.
#include "shipstab/vessel_io.h"

namespace shipstab {
VesselSpec load_vessel(const std::filesystem::path& file) {
  throw InvalidInput(file.string() + ": vessel files are not supported yet");
}
}  // namespace shipstab
