#pragma once
// The file operations the flash store and the map writer need, behind an interface, so a test can put
// a fault-injecting implementation underneath and cut the power at every single step.
//
// Durability model (POSIX): `write` makes data visible but not durable; `fsync(path)` makes the file's
// content durable; `rename` atomically replaces the target name, but the new directory entry is only
// durable after `fsync_dir` of the containing directory.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vf2::board {

class FileSystemError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FileSystem {
 public:
  virtual ~FileSystem() = default;
  // Whole-file read; nullopt when the file does not exist. Other failures throw FileSystemError.
  [[nodiscard]] virtual std::optional<std::string> read(const std::string& path) = 0;
  // Creates or truncates `path`, then writes `data` (visible, not yet durable).
  virtual void write(const std::string& path, std::string_view data) = 0;
  virtual void fsync(const std::string& path) = 0;
  virtual void rename(const std::string& from, const std::string& to) = 0;
  virtual void fsync_dir(const std::string& dir) = 0;
  virtual void remove(const std::string& path) = 0;  // no error when already absent
  virtual void make_dirs(const std::string& dir) = 0;  // like mkdir -p (mode 0755)
};

// The real thing (open/write/fsync/rename on Linux). Every failure throws FileSystemError naming the
// path, the operation and strerror.
class PosixFileSystem final : public FileSystem {
 public:
  [[nodiscard]] std::optional<std::string> read(const std::string& path) override;
  void write(const std::string& path, std::string_view data) override;
  void fsync(const std::string& path) override;
  void rename(const std::string& from, const std::string& to) override;
  void fsync_dir(const std::string& dir) override;
  void remove(const std::string& path) override;
  void make_dirs(const std::string& dir) override;
};

// The directory part of a path ("." when there is none).
[[nodiscard]] std::string parent_dir(const std::string& path);

// Replaces `path` so that after a power cut at any point it holds either its old or its new content:
// write PATH.tmp, fsync it, rename over PATH, fsync the directory.
void write_file_atomically(FileSystem& fs, const std::string& path, std::string_view data);

}  // namespace vf2::board
