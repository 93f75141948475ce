// libFuzzer target: see include/vf2/fuzz/line_protocol.hpp for what is fuzzed and which invariants are checked.
#include <cstddef>
#include <cstdint>

#include "vf2/fuzz/line_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vf2::fuzz::fuzz_line_protocol(data, size);
  return 0;
}
