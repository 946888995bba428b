#include "gesim/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "gesim/core/error.h"

namespace gesim {

namespace {

std::string Folder(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// "a FIFO", "a device", ... for the refusal's message.
const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The permission bits a new file gets: 0666 less the umask. Read from /proc, because umask()
// can only be read by setting it, which would race with other threads creating files.
mode_t NewFileMode() {
  mode_t mask = 022;
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f) != nullptr) {
      unsigned value = 0;
      if (std::sscanf(line, "Umask: %o", &value) == 1) {
        mask = static_cast<mode_t>(value);
        break;
      }
    }
    std::fclose(f);
  }
  return 0666 & ~mask;
}

[[noreturn]] void Fail(const std::string& path, const std::string& reason) {
  throw InputError(path + ": cannot write: " + reason);
}

}  // namespace

std::string ResolveOutputPath(const std::string& path) {
  std::string current = path;
  // As many links as the kernel follows (ELOOP beyond); a loop ends here too.
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(current.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return current;
    std::vector<char> target(static_cast<std::size_t>(st.st_size > 0 ? st.st_size : 255) + 1);
    const ssize_t n = ::readlink(current.c_str(), target.data(), target.size());
    if (n < 0) Fail(path, std::string("cannot read the symbolic link: ") + std::strerror(errno));
    const std::string link(target.data(), static_cast<std::size_t>(n));
    current = !link.empty() && link[0] == '/' ? link : Folder(current) + "/" + link;
  }
  Fail(path, "too many levels of symbolic links; name the file itself");
}

void RequireWritableFilePath(const std::string& path) {
  const std::string target = ResolveOutputPath(path);
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return;
  throw InputError(path + (target == path ? "" : " (a link to " + target + ")") + ": is " +
                   KindOf(st.st_mode) +
                   ", not a regular file; gesim writes its results to regular files only: name "
                   "a file");
}

unsigned ResultFileMode(const std::string& target) {
  struct stat existing {};
  if (::stat(target.c_str(), &existing) == 0) return existing.st_mode & 07777;
  return NewFileMode();
}

void SyncFolderOf(const std::string& target) {
  const int dir = ::open(Folder(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void WriteFileAtomically(const std::string& path, std::string_view content) {
  RequireWritableFilePath(path);
  const std::string target = ResolveOutputPath(path);

  // A name no other writer (thread or process) has, and a descriptor a process started
  // meanwhile does not inherit.
  std::string tmp = target + ".tmp.XXXXXX";
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);
  if (fd < 0) {
    throw InputError(path + ": cannot write: " + std::strerror(errno) +
                     "; check that the folder exists and is writable");
  }
  // mkstemp makes the file 0600; a result gets what the file had, or what a new file gets.
  bool ok = ::fchmod(fd, static_cast<mode_t>(ResultFileMode(target))) == 0;
  int error = ok ? 0 : errno;
  std::size_t done = 0;
  while (ok && done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      error = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  // On the disk before it gets the name: a crash then leaves the old file or the new, whole.
  auto check = [&](bool succeeded) {
    if (ok && !succeeded) {
      ok = false;
      error = errno;
    }
  };
  if (ok) check(::fsync(fd) == 0);
  check(::close(fd) == 0);
  if (ok) check(std::rename(tmp.c_str(), target.c_str()) == 0);
  if (!ok) {
    ::unlink(tmp.c_str());
    Fail(path, std::strerror(error));
  }
  // The rename itself is durable only once the folder is flushed.
  SyncFolderOf(target);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void RemoveEarlierResult(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::symlink_status(path, ec);
  if (std::filesystem::is_regular_file(status) || std::filesystem::is_symlink(status)) {
    std::filesystem::remove(path, ec);
  }
}

}  // namespace gesim
