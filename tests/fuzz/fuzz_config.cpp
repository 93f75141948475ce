// libFuzzer target: see include/vf2/fuzz/config.hpp for what is fuzzed and which invariants are checked.
#include <cstddef>
#include <cstdint>

#include "vf2/fuzz/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vf2::fuzz::fuzz_config(data, size);
  return 0;
}
