#pragma once
// A fault-injecting in-memory FileSystem for the power-cut tests.
//
// It models what survives a power loss on a POSIX file system: every file is an inode with its visible
// content and its durable content (set by fsync); the directory has its visible entries and its durable
// entries (set by fsync_dir of that directory). Each mutating call (write, fsync, rename, fsync_dir,
// remove) is one step; `cut_before(k)` makes step k fail with PowerCut — a write at the cut is torn
// (only its first half lands) — and every later call fails too. After a cut, `reboot(...)` gives a fresh
// disk holding one of the four combinations of {visible, durable} entries × {visible, durable} content:
// the worst cases a real disk can present.
#include <map>
#include <memory>
#include <string>

#include "vf2/board/file_system.hpp"

namespace vf2::test {

struct PowerCut : std::exception {
  const char* what() const noexcept override { return "power cut"; }
};

class SimulatedDisk final : public board::FileSystem {
 public:
  struct Inode {
    std::string visible;
    std::string durable;
  };
  enum class Entries { Visible, Durable };
  enum class Content { Visible, Durable };

  void cut_before(int step) { cut_at_ = step; }
  [[nodiscard]] int steps() const { return steps_; }
  [[nodiscard]] bool cut() const { return dead_; }

  [[nodiscard]] SimulatedDisk reboot(Entries e, Content c) const {
    SimulatedDisk d;
    for (const auto& [name, inode] : e == Entries::Visible ? visible_ : durable_) {
      auto copy = std::make_shared<Inode>();
      copy->visible = c == Content::Visible ? inode->visible : inode->durable;
      copy->durable = copy->visible;
      d.visible_[name] = copy;
      d.durable_[name] = copy;
    }
    return d;
  }

  // Direct access for tampering tests (no step counted).
  std::string& file(const std::string& path) { return visible_.at(path)->visible; }
  [[nodiscard]] bool has(const std::string& path) const { return visible_.count(path) != 0; }
  // Makes everything durable (a clean shutdown).
  void sync_all() {
    for (auto& [name, inode] : visible_) inode->durable = inode->visible;
    durable_ = visible_;
  }

  std::optional<std::string> read(const std::string& path) override {
    if (dead_) throw PowerCut{};
    auto it = visible_.find(path);
    if (it == visible_.end()) return std::nullopt;
    return it->second->visible;
  }
  void write(const std::string& path, std::string_view data) override {
    const bool torn = step();
    auto& inode = visible_[path];
    if (!inode) inode = std::make_shared<Inode>();
    inode->visible = std::string(torn ? data.substr(0, data.size() / 2) : data);
    if (torn) throw PowerCut{};
  }
  void fsync(const std::string& path) override {
    if (step()) throw PowerCut{};
    auto it = visible_.find(path);
    if (it == visible_.end()) throw board::FileSystemError(path + ": fsync of a missing file");
    it->second->durable = it->second->visible;
  }
  void rename(const std::string& from, const std::string& to) override {
    if (step()) throw PowerCut{};
    auto it = visible_.find(from);
    if (it == visible_.end()) throw board::FileSystemError(from + ": rename of a missing file");
    visible_[to] = it->second;
    visible_.erase(it);
  }
  void fsync_dir(const std::string& dir) override {
    if (step()) throw PowerCut{};
    // Commit every entry of `dir` (added, replaced or removed) to the durable directory.
    for (auto it = durable_.begin(); it != durable_.end();)
      it = board::parent_dir(it->first) == dir && !visible_.count(it->first) ? durable_.erase(it) : std::next(it);
    for (const auto& [name, inode] : visible_)
      if (board::parent_dir(name) == dir) durable_[name] = inode;
  }
  void remove(const std::string& path) override {
    if (step()) throw PowerCut{};
    visible_.erase(path);
  }
  void make_dirs(const std::string&) override {
    if (dead_) throw PowerCut{};
  }

 private:
  // Counts a step; true when the power goes at this step.
  bool step() {
    if (dead_) throw PowerCut{};
    if (steps_++ == cut_at_) {
      dead_ = true;
      return true;
    }
    return false;
  }

  std::map<std::string, std::shared_ptr<Inode>> visible_;
  std::map<std::string, std::shared_ptr<Inode>> durable_;
  int steps_ = 0;
  int cut_at_ = -1;
  bool dead_ = false;
};

}  // namespace vf2::test
