#include "config_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace vf2ctl {

std::optional<std::string> read_text_file(const std::string& path, std::string& error) {
  // fopen, not ifstream: errno is set by the call that failed, so the reason (no such file, permission
  // denied, is a directory) is the real one.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    error = std::string("cannot open: ") + std::strerror(errno);
    return std::nullopt;
  }
  std::string text;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) {
    error = std::string("cannot read: ") + std::strerror(err);
    return std::nullopt;
  }
  return text;
}

std::optional<vf2::config::Config> load_config_file(const std::string& path) {
  if (path.empty()) return vf2::config::load_config("", "<built-in default>").config;
  std::string error;
  const auto text = read_text_file(path, error);
  if (!text) {
    std::fprintf(stderr, "vf2ctl: %s: %s\n", path.c_str(), error.c_str());
    return std::nullopt;
  }
  const vf2::config::LoadResult r = vf2::config::load_config(*text, path);
  std::fputs(r.diagnostics.to_string().c_str(), stderr);
  if (!r.ok()) {
    std::fprintf(stderr, "vf2ctl: %s: %zu error(s); nothing was done\n", path.c_str(), r.diagnostics.errors.size());
    return std::nullopt;
  }
  return r.config;
}

}  // namespace vf2ctl
