#include "vf2/board/file_system.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace vf2::board {

namespace {

[[noreturn]] void fail(const std::string& op, const std::string& path, int err) {
  throw FileSystemError(path + ": " + op + " failed: " + std::strerror(err));
}

// Closes on scope exit so an exception never leaks a descriptor.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

void fsync_path(const std::string& path, int flags, const char* what) {
  Fd f{::open(path.c_str(), flags | O_CLOEXEC)};
  if (f.fd < 0) fail(std::string("open for ") + what, path, errno);
  if (::fsync(f.fd) != 0) fail(what, path, errno);
}

}  // namespace

std::optional<std::string> PosixFileSystem::read(const std::string& path) {
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) {
    if (errno == ENOENT) return std::nullopt;
    fail("open", path, errno);
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) fail("stat", path, errno);
  if (S_ISDIR(st.st_mode)) throw FileSystemError(path + ": is a directory, expected a file");
  std::string out;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("read", path, errno);
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

void PosixFileSystem::write(const std::string& path, std::string_view data) {
  Fd f{::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
  if (f.fd < 0) fail("open for writing", path, errno);
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(f.fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", path, errno);
    }
    done += static_cast<std::size_t>(n);
  }
  const int fd = f.fd;
  f.fd = -1;
  if (::close(fd) != 0) fail("close", path, errno);
}

void PosixFileSystem::fsync(const std::string& path) { fsync_path(path, O_RDONLY, "fsync"); }

void PosixFileSystem::rename(const std::string& from, const std::string& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) fail("rename to " + to, from, errno);
}

void PosixFileSystem::fsync_dir(const std::string& dir) { fsync_path(dir, O_RDONLY | O_DIRECTORY, "fsync of directory"); }

void PosixFileSystem::remove(const std::string& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) fail("unlink", path, errno);
}

void PosixFileSystem::make_dirs(const std::string& dir) {
  std::string partial;
  std::size_t pos = 0;
  while (pos <= dir.size()) {
    const std::size_t next = dir.find('/', pos);
    const std::size_t end = next == std::string::npos ? dir.size() : next;
    partial = dir.substr(0, end);
    if (!partial.empty() && ::mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) fail("mkdir", partial, errno);
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) fail("stat", dir, errno);
  if (!S_ISDIR(st.st_mode)) throw FileSystemError(dir + ": exists and is not a directory");
}

std::string parent_dir(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

void write_file_atomically(FileSystem& fs, const std::string& path, std::string_view data) {
  const std::string tmp = path + ".tmp";
  fs.write(tmp, data);
  fs.fsync(tmp);
  fs.rename(tmp, path);
  fs.fsync_dir(parent_dir(path));
}

}  // namespace vf2::board
