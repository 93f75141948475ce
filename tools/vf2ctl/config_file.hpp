#pragma once
// Reading a configuration file for a vf2ctl command: the file's text through vf2::config, with the
// diagnostics printed to stderr. Returns nullopt (and prints why) when the file is unreadable or bad.
#include <optional>
#include <string>

#include "vf2/config/config.hpp"

namespace vf2ctl {

// Empty path: the built-in default (the thesis model). Warnings are printed, errors refuse.
[[nodiscard]] std::optional<vf2::config::Config> load_config_file(const std::string& path);

// On failure `error` is the reason without the path ("cannot open: No such file or directory"): the caller
// names the file once.
[[nodiscard]] std::optional<std::string> read_text_file(const std::string& path, std::string& error);

}  // namespace vf2ctl
