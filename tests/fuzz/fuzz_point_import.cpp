// libFuzzer target: see include/vf2/fuzz/point_import.hpp for what is fuzzed and which invariants are checked.
#include <cstddef>
#include <cstdint>

#include "vf2/fuzz/point_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vf2::fuzz::fuzz_point_import(data, size);
  return 0;
}
