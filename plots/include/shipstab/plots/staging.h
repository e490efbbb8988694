// A folder of output files built out of sight and published in one step, so that a run that
// fails leaves the previous output as it was (the report's DIR).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace shipstab::plots {

class StagingFolder {
 public:
  /// Creates an empty hidden staging folder for `destination`: a sibling ".NAME.staging-XXXXXX"
  /// (mkdtemp) when the destination is missing or a real folder, inside it when the destination
  /// is a symlink to a folder or its parent is not writable (the link is never replaced). Missing
  /// parent folders are created. Throws InvalidInput naming the destination if it exists and is
  /// not a folder, or no staging folder can be made.
  explicit StagingFolder(std::filesystem::path destination);
  /// Removes the staging folder and its files unless published.
  ~StagingFolder();
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& destination() const { return destination_; }

  /// Moves the staged files to the destination (every step a rename in one file system):
  ///  - destination missing: the staging folder becomes it;
  ///  - a real folder whose entries are all regular files `replaceable(name)` accepts (the
  ///    previous output): swapped for the staging folder, then the old one is deleted;
  ///  - otherwise (a symlink to a folder, or other entries: files of the user, sub-folders):
  ///    each staged file is renamed into it, replacing files of the same name only; nothing
  ///    else there is touched.
  /// Throws InvalidInput if a rename fails (a swap is undone first).
  void publish(const std::function<bool(const std::string&)>& replaceable);

 private:
  std::filesystem::path destination_;
  std::filesystem::path staging_;
  bool inside_{false};  ///< staging folder inside the destination
  bool published_{false};
};

}  // namespace shipstab::plots
