#include "shipstab/plots/staging.h"

#include <fmt/format.h>
#include <stdlib.h>  // mkdtemp
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "shipstab/types.h"

namespace shipstab::plots {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& destination, const std::string& what) {
  throw InvalidInput(fmt::format("'{}': {}", destination.string(), what));
}

// mkdtemp(folder / ".STEM.KIND-XXXXXX").
fs::path make_hidden_folder(const fs::path& folder, const std::string& stem, const char* kind,
                            const fs::path& destination) {
  std::string pattern = (folder / fmt::format(".{}.{}-XXXXXX", stem, kind)).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    fail(destination, fmt::format("cannot create a {} folder in '{}': {}", kind, folder.string(),
                                  std::strerror(errno)));
  return pattern;
}

bool writable_folder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && ::access(p.c_str(), W_OK | X_OK) == 0;
}

// Every entry of `folder` is a regular file (not a symlink) that `replaceable` accepts.
bool only_replaceable_files(const fs::path& folder,
                            const std::function<bool(const std::string&)>& replaceable) {
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (!it->is_regular_file(ec) || it->is_symlink(ec) ||
        !replaceable(it->path().filename().string()))
      return false;
  return !ec;
}

}  // namespace

StagingFolder::StagingFolder(fs::path destination) : destination_(std::move(destination)) {
  if (destination_.filename().empty()) destination_ = destination_.parent_path();  // "dir/"
  std::error_code ec;
  const auto link = fs::symlink_status(destination_, ec);
  const fs::path parent =
      destination_.has_parent_path() ? destination_.parent_path() : fs::path(".");
  const std::string stem = destination_.filename().string();
  if (fs::exists(link)) {
    if (!fs::is_directory(destination_, ec)) fail(destination_, "exists and is not a folder");
    inside_ = fs::is_symlink(link) || !writable_folder(parent);
  } else {
    fs::create_directories(parent, ec);
    if (ec) fail(destination_, fmt::format("cannot create folder: {}", ec.message()));
  }
  staging_ = inside_ ? make_hidden_folder(destination_, "shipstab", "staging", destination_)
                     : make_hidden_folder(parent, stem, "staging", destination_);
}

StagingFolder::~StagingFolder() {
  if (published_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // our own files only; remove_all does not follow symlinks
}

void StagingFolder::publish(const std::function<bool(const std::string&)>& replaceable) {
  std::error_code ec;
  if (!inside_ && !fs::exists(fs::symlink_status(destination_, ec))) {
    fs::rename(staging_, destination_, ec);
    if (ec) fail(destination_, fmt::format("cannot publish the new folder: {}", ec.message()));
    published_ = true;
    return;
  }
  if (!inside_ && only_replaceable_files(destination_, replaceable)) {
    const fs::path parent =
        destination_.has_parent_path() ? destination_.parent_path() : fs::path(".");
    // rename(2) replaces an empty folder: the old output goes into a fresh empty one.
    const fs::path old =
        make_hidden_folder(parent, destination_.filename().string(), "old", destination_);
    fs::rename(destination_, old, ec);
    if (ec) {
      fs::remove(old, ec);
      fail(destination_, "cannot move the previous folder aside");
    }
    fs::rename(staging_, destination_, ec);
    if (ec) {
      const std::string why = ec.message();
      fs::rename(old, destination_, ec);  // undo: the previous output stays
      fail(destination_, fmt::format("cannot publish the new folder: {}", why));
    }
    published_ = true;
    fs::remove_all(old, ec);  // regular files of the previous output only
    return;
  }
  // Merge: file by file into the existing folder (the staged files are regular files).
  std::vector<fs::path> staged;
  for (const auto& e : fs::directory_iterator(staging_)) staged.push_back(e.path());
  for (const auto& file : staged) {
    fs::rename(file, destination_ / file.filename(), ec);
    if (ec)
      fail(destination_,
           fmt::format("cannot move '{}' into place: {}", file.filename().string(), ec.message()));
  }
  published_ = true;
  fs::remove(staging_, ec);
}

}  // namespace shipstab::plots
