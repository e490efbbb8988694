#include "output.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>

#include "cli_common.h"
#include "shipstab/types.h"

namespace shipstab::cli {

namespace {

namespace fs = std::filesystem;

mode_t g_umask = 022;

// Temporary files the signal handler removes. Only the main thread registers; the handler reads
// `used` (set after the path is complete) and calls only async-signal-safe functions.
struct TempSlot {
  volatile std::sig_atomic_t used{0};
  std::array<char, 4096> path{};
};
std::array<TempSlot, 8> g_slots;

int register_temp(const std::string& path) {
  if (path.size() >= g_slots[0].path.size()) return -1;
  for (std::size_t i = 0; i < g_slots.size(); ++i) {
    if (g_slots[i].used) continue;
    std::memcpy(g_slots[i].path.data(), path.c_str(), path.size() + 1);
    g_slots[i].used = 1;
    return static_cast<int>(i);
  }
  return -1;
}

void unregister_temp(int slot) {
  if (slot >= 0) g_slots[static_cast<std::size_t>(slot)].used = 0;
}

extern "C" void on_fatal_signal(int sig) {
  for (auto& s : g_slots)
    if (s.used) ::unlink(s.path.data());
  char msg[] = "shipstab: error: interrupted by signal 00, no output written\n";
  char* digits = std::strstr(msg, "00");
  digits[0] = static_cast<char>('0' + (sig / 10) % 10);
  digits[1] = static_cast<char>('0' + sig % 10);
  [[maybe_unused]] const auto n = ::write(2, msg, sizeof(msg) - 1);
  ::_exit(128 + sig);
}

// Writes everything; returns 0 or the errno of the failing write.
int write_all(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {  // a non-blocking stdout: wait, retry
        pollfd pfd{fd, POLLOUT, 0};
        if (::poll(&pfd, 1, -1) >= 0) continue;
      }
      return errno;
    }
    if (n == 0) return EIO;
    text.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

// The file an output path names: symbolic links followed (up to 40), so that the link is kept
// and its target written; the folder made canonical. Throws UsageError naming the flag.
fs::path resolve_target(const std::string& path, const std::string& flag) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) throw UsageError(fmt::format("{} '{}': {}", flag, path, ec.message()));
  for (int i = 0;; ++i) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) break;
    if (i == 40)
      throw UsageError(fmt::format("{} '{}': too many levels of symbolic links", flag, path));
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw UsageError(fmt::format("{} '{}': {}", flag, path, ec.message()));
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  const fs::path name = p.filename();
  if (name.empty() || name == "." || name == "..")
    throw UsageError(fmt::format("{} '{}': is a directory", flag, path));
  const fs::path dir = fs::canonical(p.parent_path(), ec);
  if (ec || !fs::is_directory(dir, ec))
    throw UsageError(
        fmt::format("{} '{}': folder '{}' does not exist", flag, path, p.parent_path().string()));
  return dir / name;
}

// stat() of an existing path (links followed); false if it does not exist.
bool stat_of(const std::string& path, struct stat& st) {
  return !path.empty() && ::stat(path.c_str(), &st) == 0;
}

bool same_file(const std::string& a, const fs::path& a_resolved, const std::string& b,
               const fs::path& b_resolved) {
  struct stat sa {
  }, sb{};
  if (stat_of(a, sa) && stat_of(b, sb)) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  return !a_resolved.empty() && a_resolved == b_resolved;
}

}  // namespace

void init_output_layer() {
  g_umask = ::umask(0);
  ::umask(g_umask);
  // Keep descriptors 0–2 occupied: a closed stdout would otherwise be handed to the first file
  // we open, and "printing" would write into it. Read-only, so writes to it fail (EBADF).
  for (int fd = 0; fd <= 2; ++fd)
    if (::fcntl(fd, F_GETFD) == -1 && errno == EBADF) {
      const int got = ::open("/dev/null", O_RDONLY);
      if (got >= 0 && got != fd) ::close(got);
    }
  std::signal(SIGPIPE, SIG_IGN);  // a closed pipe (gnuplot, `| head`) is an error, not a kill
  std::signal(SIGXFSZ, SIG_IGN);  // RLIMIT_FSIZE: write() fails with EFBIG, reported
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // nohup / background job: stay ignored
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sigfillset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

void write_stdout(std::string_view text) {
  if (const int err = write_all(STDOUT_FILENO, text); err != 0)
    throw InvalidInput(fmt::format("cannot write to stdout: {}",
                                   err == EBADF ? "stdout is closed" : std::strerror(err)));
}

void write_stderr(std::string_view text) {
  (void)write_all(STDERR_FILENO, text);
}

OutputTarget::OutputTarget(std::string path, std::string flag)
    : path_(std::move(path)), flag_(std::move(flag)) {}

void OutputTarget::check(const std::vector<InputFile>& inputs,
                         const std::vector<const OutputTarget*>& others) const {
  if (path_.empty()) return;
  const fs::path resolved = resolve_target(path_, flag_);
  struct stat st {};
  const bool exists = stat_of(path_, st);
  if (exists && S_ISDIR(st.st_mode))
    throw UsageError(fmt::format("{} '{}': is a directory", flag_, path_));
  for (const auto& in : inputs) {
    if (in.path.empty()) continue;
    std::error_code ec;
    if (same_file(path_, resolved, in.path, fs::weakly_canonical(in.path, ec)))
      throw UsageError(fmt::format("{} '{}' is the same file as {} '{}' (it would be destroyed)",
                                   flag_, path_, in.flag, in.path));
  }
  for (const auto* other : others) {
    if (other == nullptr || other->path_.empty()) continue;
    if (same_file(path_, resolved, other->path_, resolve_target(other->path_, other->flag_)))
      throw UsageError(fmt::format("{} '{}' is the same file as {} '{}'", flag_, path_,
                                   other->flag_, other->path_));
  }
  if (exists && !S_ISREG(st.st_mode)) return;  // a device or FIFO: written directly
  // access(W_OK) says yes to root everywhere (even /proc): create and remove a probe file.
  std::string probe = (resolved.parent_path() / ".shipstab-write-test.XXXXXX").string();
  const int fd = ::mkostemp(probe.data(), O_CLOEXEC);
  if (fd < 0)
    throw UsageError(fmt::format("{} '{}': folder '{}' is not writable ({})", flag_, path_,
                                 resolved.parent_path().string(), std::strerror(errno)));
  ::close(fd);
  ::unlink(probe.c_str());
}

OutputStream::OutputStream(OutputTarget target) : target_(std::move(target)) {}

OutputStream::~OutputStream() {
  if (!committed_) discard();
}

void OutputStream::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  unregister_temp(slot_);
  slot_ = -1;
  temp_.clear();
}

void OutputStream::fail(std::string_view what, int err) {
  discard();
  throw InvalidInput(fmt::format("cannot write {} '{}': {}{}", target_.flag_, target_.path_, what,
                                 std::strerror(err)));
}

void OutputStream::open() {
  if (target_.is_stdout() || fd_ >= 0) return;
  struct stat st {};
  if (stat_of(target_.path_, st) && !S_ISREG(st.st_mode)) {
    // A device, FIFO or terminal: written in place, never unlinked or replaced.
    final_ = target_.path_;
    fd_ = ::open(final_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd_ < 0) fail("", errno);
    return;
  }
  const fs::path resolved = resolve_target(target_.path_, target_.flag_);
  final_ = resolved.string();
  std::string tmpl =
      (resolved.parent_path() / ("." + resolved.filename().string() + ".tmp.XXXXXX")).string();
  fd_ = ::mkostemp(tmpl.data(), O_CLOEXEC);  // O_CREAT | O_EXCL, mode 0600, random name
  if (fd_ < 0) fail("", errno);
  temp_ = tmpl;
  slot_ = register_temp(temp_);
}

const std::string& OutputStream::open_named(std::string_view format) {
  if (target_.is_stdout())
    throw UsageError(
        fmt::format("{}: {} output needs a file name (not stdout)", target_.flag_, format));
  open();
  if (temp_.empty())
    throw UsageError(fmt::format("{} '{}': {} output needs a regular file", target_.flag_,
                                 target_.path_, format));
  return temp_;
}

void OutputStream::write(std::string_view text) {
  if (target_.is_stdout()) {
    write_stdout(text);
    return;
  }
  if (fd_ < 0) open();
  if (const int err = write_all(fd_, text); err != 0) fail("", err);
}

void OutputStream::commit() {
  if (target_.is_stdout() || committed_) return;
  if (fd_ < 0) open();
  if (temp_.empty()) {  // written directly
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) fail("", errno);
    committed_ = true;
    return;
  }
  // A replaced file keeps its mode (and, for root, its owner); a new one gets 0666 & ~umask.
  struct stat old {};
  const bool replacing = ::stat(final_.c_str(), &old) == 0 && S_ISREG(old.st_mode);
  const mode_t mode = replacing ? (old.st_mode & 07777) : (0666 & ~g_umask);
  if (::fchmod(fd_, mode) != 0) fail("", errno);
  if (replacing && ::geteuid() == 0) (void)::fchown(fd_, old.st_uid, old.st_gid);
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) fail("", errno);
  if (::rename(temp_.c_str(), final_.c_str()) != 0) fail("", errno);
  unregister_temp(slot_);
  slot_ = -1;
  temp_.clear();
  committed_ = true;
}

void write_output(const OutputTarget& target, std::string_view content) {
  OutputStream out(target);
  out.open();
  out.write(content);
  out.commit();
}

}  // namespace shipstab::cli
