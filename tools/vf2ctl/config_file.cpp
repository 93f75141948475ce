#include "config_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vf2ctl {

std::optional<std::string> read_text_file(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open: " + std::strerror(errno);
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::optional<vf2::config::Config> load_config_file(const std::string& path) {
  if (path.empty()) return vf2::config::load_config("", "<built-in default>").config;
  std::string error;
  const auto text = read_text_file(path, error);
  if (!text) {
    std::fprintf(stderr, "vf2ctl: %s\n", error.c_str());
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
