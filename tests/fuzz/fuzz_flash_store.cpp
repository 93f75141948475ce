// libFuzzer target: see include/vf2/fuzz/flash_store.hpp for what is fuzzed and which invariants are checked.
#include <cstddef>
#include <cstdint>

#include "vf2/fuzz/flash_store.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vf2::fuzz::fuzz_flash_store(data, size);
  return 0;
}
