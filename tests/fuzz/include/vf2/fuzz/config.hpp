#pragma once
// Fuzz entry: the configuration loader and validator (core/config, vf2::config::load_config). The input is
// the TOML text. load_config promises never to throw for bad content (every problem is a Diagnostic), so
// any exception escaping it is a finding. The effective values are collected too (the ValueSink path), and
// every error must format to a message.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vf2/config/config.hpp"
#include "vf2/fuzz/check.hpp"

namespace vf2::fuzz {

inline void fuzz_config(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  config::ValueSink values;
  const config::LoadResult r = config::load_config(text, "fuzz.toml", &values);
  if (!r.ok()) {
    for (const auto& d : r.diagnostics.errors) VF2_FUZZ_CHECK(!config::format(d).empty());
  }
}

}  // namespace vf2::fuzz
