// libFuzzer target: see include/vf2/fuzz/map_file.hpp for what is fuzzed and which invariants are checked.
#include <cstddef>
#include <cstdint>

#include "vf2/fuzz/map_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vf2::fuzz::fuzz_map_file(data, size);
  return 0;
}
