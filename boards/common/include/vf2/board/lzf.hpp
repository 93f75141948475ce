#pragma once
// LZF decompression, as used by PCD "binary_compressed" data. Written from the format's description:
// a stream of runs, each starting with a control byte c:
//   c < 32   literal run: the next c + 1 bytes are copied to the output;
//   c >= 32  back-reference: length L = c >> 5 (if L == 7, the next byte is added to it), then the
//            next byte b; copy L + 2 bytes starting ((c & 0x1f) << 8) + b + 1 bytes back in the output
//            (byte by byte: source and destination may overlap, which is how runs repeat).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vf2::board {

class LzfError : public std::runtime_error {
 public:
  LzfError(std::size_t offset, const std::string& what) : std::runtime_error(what), offset_(offset) {}
  // Offset into the compressed input where the problem was found.
  [[nodiscard]] std::size_t offset() const { return offset_; }
 private:
  std::size_t offset_;
};

// Decompresses `in`, which must expand to exactly `expected_size` bytes; throws LzfError otherwise
// (overrun of the input, a back-reference before the start, output longer or shorter than expected).
[[nodiscard]] std::string lzf_decompress(std::string_view in, std::size_t expected_size);

// A simple greedy LZF compressor (hash of 3 bytes, one candidate): used by tests and fixture
// generation; its output is any valid LZF stream, not byte-identical to liblzf's.
[[nodiscard]] std::string lzf_compress(std::string_view in);

}  // namespace vf2::board
