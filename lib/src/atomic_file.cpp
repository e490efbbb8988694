#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "shipstab/vessel_io.h"

namespace shipstab {

namespace {

[[noreturn]] void cannot_write(const std::filesystem::path& file, int err) {
  throw InvalidInput(fmt::format("cannot write {}: {}", file.string(), std::strerror(err)));
}

int write_all(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

// The file a path names, symbolic links followed (the link is kept, its target replaced).
std::filesystem::path resolve_links(std::filesystem::path p) {
  for (int i = 0; i < 40; ++i) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    const auto link = std::filesystem::read_symlink(p);
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  return p;
}

}  // namespace

// A device or FIFO is written in place (never unlinked). Otherwise a mkstemp file (O_EXCL,
// random name) in the resolved target's folder is renamed over it: a replaced file keeps its
// mode, a new one gets 0666 & ~umask.
void write_file_atomically(const std::filesystem::path& file, std::string_view content) {
  namespace fs = std::filesystem;
  struct stat st {};
  if (::stat(file.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
    const int fd = ::open(file.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) cannot_write(file, errno);
    const int err = write_all(fd, content);
    if (::close(fd) != 0 && err == 0) cannot_write(file, errno);
    if (err != 0) cannot_write(file, err);
    return;
  }
  const fs::path target = resolve_links(file);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // mkstemp in the target folder so the final rename stays within one file system.
  std::string name = target.filename().string();  // ".NAME.tmp.XXXXXX" (no operator+: GCC 12
  name.insert(0, 1, '.');                         // warns -Wrestrict on it)
  name.append(".tmp.XXXXXX");
  std::string tmpl = (dir / name).string();
  const int fd = ::mkostemp(tmpl.data(), O_CLOEXEC);
  if (fd < 0) cannot_write(file, errno);
  auto fail = [&](int err) {
    ::close(fd);
    ::unlink(tmpl.c_str());
    cannot_write(file, err);
  };
  if (const int err = write_all(fd, content); err != 0) fail(err);
  const bool replacing = ::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode);
  mode_t mode = 0;
  if (replacing) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  if (::fchmod(fd, mode) != 0) fail(errno);
  if (::close(fd) != 0 || std::rename(tmpl.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmpl.c_str());
    cannot_write(file, err);
  }
}

}  // namespace shipstab
