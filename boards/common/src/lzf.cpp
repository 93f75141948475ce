#include "vf2/board/lzf.hpp"

#include <array>
#include <vector>

namespace vf2::board {

std::string lzf_decompress(std::string_view in, std::size_t expected_size) {
  std::string out;
  out.reserve(expected_size);
  std::size_t ip = 0;
  auto byte_at = [&](std::size_t i) { return static_cast<std::uint8_t>(in[i]); };
  while (ip < in.size()) {
    const std::size_t run_start = ip;
    const std::uint8_t ctrl = byte_at(ip++);
    if (ctrl < 32) {
      const std::size_t len = std::size_t{ctrl} + 1;
      if (len > in.size() - ip)
        throw LzfError(run_start, "literal run of " + std::to_string(len) + " bytes runs past the end of the compressed data (" +
                                      std::to_string(in.size() - ip) + " left)");
      if (len > expected_size - out.size())
        throw LzfError(run_start, "data expands beyond the stated uncompressed size of " + std::to_string(expected_size) + " bytes");
      out.append(in.substr(ip, len));
      ip += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in.size()) throw LzfError(run_start, "back-reference length byte missing at the end of the compressed data");
      len += byte_at(ip++);
    }
    len += 2;
    if (ip >= in.size()) throw LzfError(run_start, "back-reference offset byte missing at the end of the compressed data");
    const std::size_t distance = ((std::size_t{ctrl} & 0x1f) << 8) + byte_at(ip++) + 1;
    if (distance > out.size())
      throw LzfError(run_start, "back-reference " + std::to_string(distance) + " bytes back, but only " +
                                    std::to_string(out.size()) + " bytes are decoded so far");
    if (len > expected_size - out.size())
      throw LzfError(run_start, "data expands beyond the stated uncompressed size of " + std::to_string(expected_size) + " bytes");
    std::size_t from = out.size() - distance;
    for (std::size_t i = 0; i < len; ++i) out.push_back(out[from++]);
  }
  if (out.size() != expected_size)
    throw LzfError(in.size(), "data expands to " + std::to_string(out.size()) + " bytes, the stated uncompressed size is " +
                                  std::to_string(expected_size));
  return out;
}

std::string lzf_compress(std::string_view in) {
  constexpr std::size_t kMaxDistance = 8192;     // 13 bits of offset, +1
  constexpr std::size_t kMaxMatch = 7 + 255 + 2;  // 264
  constexpr std::size_t kMaxLiteral = 32;
  std::string out;
  std::string literal;
  auto flush_literal = [&] {
    std::size_t pos = 0;
    while (pos < literal.size()) {
      const std::size_t n = std::min(kMaxLiteral, literal.size() - pos);
      out.push_back(static_cast<char>(n - 1));
      out.append(literal, pos, n);
      pos += n;
    }
    literal.clear();
  };
  std::vector<std::size_t> table(1u << 14, SIZE_MAX);
  auto hash3 = [&](std::size_t i) {
    const auto a = static_cast<std::uint32_t>(static_cast<std::uint8_t>(in[i]));
    const auto b = static_cast<std::uint32_t>(static_cast<std::uint8_t>(in[i + 1]));
    const auto c = static_cast<std::uint32_t>(static_cast<std::uint8_t>(in[i + 2]));
    return static_cast<std::size_t>(((a << 16) | (b << 8) | c) * 2654435761u >> 18) & ((1u << 14) - 1);
  };
  std::size_t i = 0;
  while (i < in.size()) {
    std::size_t match = 0;
    std::size_t distance = 0;
    if (i + 3 <= in.size()) {
      const std::size_t h = hash3(i);
      const std::size_t cand = table[h];
      table[h] = i;
      if (cand != SIZE_MAX && i - cand <= kMaxDistance) {
        while (match < kMaxMatch && i + match < in.size() && in[cand + match] == in[i + match]) ++match;
        distance = i - cand;
      }
    }
    if (match >= 3) {
      flush_literal();
      const std::size_t len = match - 2;
      const std::size_t off = distance - 1;
      if (len < 7) {
        out.push_back(static_cast<char>((len << 5) | (off >> 8)));
      } else {
        out.push_back(static_cast<char>((7u << 5) | (off >> 8)));
        out.push_back(static_cast<char>(len - 7));
      }
      out.push_back(static_cast<char>(off & 0xff));
      i += match;
    } else {
      literal.push_back(in[i]);
      ++i;
    }
  }
  flush_literal();
  return out;
}

}  // namespace vf2::board
