// The output layer of every `shipstab` verb (README "Output guarantees"):
//  - stdout: every byte written with write(2) and checked; a full disk, a closed stdout or a
//    closed pipe is a failure (exit 1, one line), never exit 0 with missing output.
//  - --out FILE (regular or new): written to a mkstemp temporary file (O_EXCL, random name) in
//    the folder of the resolved target (symbolic links followed, the link itself kept), then
//    renamed over it. A new file gets mode 0666 & ~umask, a replaced file keeps its mode (and,
//    as root, its owner).
//  - --out naming a device, FIFO or other non-regular file: written directly, never unlinked
//    or replaced.
//  - an output that is the same file as an input or another output (device and inode, or the
//    same resolved path) is refused before any work (exit 2, naming the flag).
//  - SIGINT, SIGTERM, SIGHUP, SIGQUIT: the temporary files are removed, one line on stderr, exit
//    128 + signal number. SIGPIPE and SIGXFSZ are ignored (the write then fails and is reported).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace shipstab::cli {

/// Called once at the start of main(): signal handlers, the umask, and fds 0–2 kept occupied
/// (a closed stdout is reopened read-only, so writes to it fail instead of landing in a file
/// that happens to get descriptor 1).
void init_output_layer();

/// Writes all of `text` to stdout; throws InvalidInput("cannot write to stdout: …") on failure.
void write_stdout(std::string_view text);
/// Writes to stderr, best effort (a failing stderr has nowhere to be reported).
void write_stderr(std::string_view text);

/// A file the verb reads (--vessel, --scenario, the scenario's vessel): an output may not be it.
struct InputFile {
  std::string flag;  ///< e.g. "--vessel"
  std::string path;
};

/// Where an output goes. Empty path: stdout.
class OutputTarget {
 public:
  OutputTarget() = default;
  OutputTarget(std::string path, std::string flag);

  bool is_stdout() const { return path_.empty(); }
  const std::string& path() const { return path_; }
  const std::string& flag() const { return flag_; }

  /// Checks before any work (UsageError naming the flag): the folder exists and is writable,
  /// the target is not a folder, not the same file as any of `inputs` or `others`.
  void check(const std::vector<InputFile>& inputs,
             const std::vector<const OutputTarget*>& others = {}) const;

 private:
  friend class OutputStream;
  std::string path_{}, flag_{"--out"};
};

/// A stream to one target: open() (temporary file or device), write() any number of times,
/// commit() (rename into place). Destroyed without commit(): the temporary file is removed and
/// an existing target is left untouched.
class OutputStream {
 public:
  explicit OutputStream(OutputTarget target);
  ~OutputStream();
  OutputStream(const OutputStream&) = delete;
  OutputStream& operator=(const OutputStream&) = delete;

  void open();
  void write(std::string_view text);
  /// For a library that writes by file name (HDF5): opens as open() and returns the temporary
  /// file to write, which commit() then renames into place. Refuses stdout and non-regular
  /// targets (UsageError naming the flag: such a file format needs to seek).
  const std::string& open_named(std::string_view format);
  void commit();

 private:
  [[noreturn]] void fail(std::string_view what, int err);
  void discard();
  OutputTarget target_;
  std::string final_{};  ///< resolved target path
  std::string temp_{};   ///< temporary file (empty: writing directly)
  int fd_{-1};
  int slot_{-1};  ///< signal-handler registration of temp_
  bool committed_{false};
};

/// The whole content at once: open, write, commit.
void write_output(const OutputTarget& target, std::string_view content);

}  // namespace shipstab::cli
