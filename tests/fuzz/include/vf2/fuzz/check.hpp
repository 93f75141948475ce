#pragma once
// VF2_FUZZ_CHECK: an invariant of the code under test. A violation prints what failed and aborts, which
// libFuzzer reports as a crash (and the g++ regression test as a failed run) — the same as a sanitizer.
#include <cstdio>
#include <cstddef>
#include <cstdlib>

#define VF2_FUZZ_CHECK(cond)                                                                     \
  do {                                                                                           \
    if (!(cond)) {                                                                               \
      std::fprintf(stderr, "%s:%d: fuzz invariant violated: %s\n", __FILE__, __LINE__, #cond);   \
      std::abort();                                                                              \
    }                                                                                            \
  } while (false)

namespace vf2::fuzz {

// Reads little-endian integers from the front of the input, zero once it runs out (never past the end).
class ByteReader {
 public:
  ByteReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  unsigned char u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  unsigned u16() { return static_cast<unsigned>(u8()) | (static_cast<unsigned>(u8()) << 8U); }
  unsigned long u32() { return static_cast<unsigned long>(u16()) | (static_cast<unsigned long>(u16()) << 16U); }
  [[nodiscard]] std::size_t remaining() const { return size_ - pos_; }
  [[nodiscard]] const unsigned char* rest() const { return data_ + pos_; }
  void skip(std::size_t n) { pos_ = n > remaining() ? size_ : pos_ + n; }

 private:
  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace vf2::fuzz
