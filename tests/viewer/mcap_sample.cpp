// Writes MCAP files for the independent reader's check (check_mcap.mjs, @mcap/core):
//   vf2_mcap_sample DIR [zstd|none]     (chunk compression; default zstd, as vf2d and vf2hil record)
//   DIR/sample.mcap          700 messages on 3 channels in small chunks, and sample.expected.json (what was written)
//   DIR/cut.mcap             sample.mcap cut in the middle of its fourth chunk (a power cut), and cut.min
//                            (messages a reader must recover: those of the three chunks before the cut)
//   DIR/corrupt.mcap         sample.mcap with one byte of a message changed (the negative control; with
//                            zstd, one byte of the fourth chunk's compressed records)
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "vf2/viewer/mcap_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: vf2_mcap_sample DIR [zstd|none]\n");
    return 2;
  }
  const std::string dir = argv[1];
  vf2::viewer::McapWriter w;
  vf2::viewer::McapOptions opt;
  opt.chunk_bytes = 4096;
  std::string error;
  if (!vf2::viewer::parse_mcap_compression(argc == 3 ? argv[2] : "zstd", opt.compression, error)) {
    std::fprintf(stderr, "vf2_mcap_sample: %s\n", error.c_str());
    return 2;
  }
  if (!w.open(dir + "/sample.mcap", opt, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const char* topics[] = {"/a", "/b", "/c"};
  std::uint16_t ch[3];
  const std::uint16_t schema = w.add_schema("test.Sample", "jsonschema", R"({"type":"object"})");
  for (int i = 0; i < 3; ++i) ch[i] = w.add_channel(i == 2 ? 0 : schema, topics[i], "json", {{"index", std::to_string(i)}});
  nlohmann::ordered_json expected;
  expected["messages"] = nlohmann::ordered_json::array();
  int per[3] = {0, 0, 0};
  for (std::uint64_t k = 0; k < 700; ++k) {
    const int c = k % 7 == 0 ? 2 : static_cast<int>(k % 2);  // uneven counts per channel
    const std::uint64_t t = 1'000'000'000ULL + k * 1'000'000ULL;
    const std::string data = "{\"k\":" + std::to_string(k) + ",\"text\":\"" + std::string(static_cast<std::size_t>(k % 50), 'x') + "\"}";
    if (!w.write(ch[c], t, t + 5, data)) {
      std::fprintf(stderr, "write refused: %s\n", w.error().c_str());
      return 1;
    }
    ++per[c];
    expected["messages"].push_back({{"topic", topics[c]}, {"log_time", t}, {"data", data}});
  }
  if (!w.close(error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  expected["chunks"] = w.stats().chunks;
  expected["compression"] = opt.compression;
  expected["per_topic"] = {{"/a", per[0]}, {"/b", per[1]}, {"/c", per[2]}};
  std::ofstream(dir + "/sample.expected.json") << expected.dump(1) << "\n";

  std::ifstream in(dir + "/sample.mcap", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto& ends = w.chunk_ends();
  if (ends.size() < 5) {
    std::fprintf(stderr, "expected at least 5 chunks, got %zu\n", ends.size());
    return 1;
  }
  const std::uint64_t cut = (ends[2].offset + ends[3].offset) / 2;
  std::ofstream(dir + "/cut.mcap", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
  std::ofstream(dir + "/cut.min") << ends[2].messages << "\n";
  std::string corrupt = bytes;
  if (opt.compression.empty()) {
    const std::size_t at = corrupt.find("\"k\":350");
    if (at == std::string::npos) return 1;
    corrupt[at + 5] = '9';  // "k":390: the chunk's CRC no longer matches
  } else {
    // The fourth chunk starts where the third one's indexes end; its Chunk record has 53 bytes before the
    // records (opcode, length, start, end, size, CRC, "zstd", records length): a byte well inside them.
    const std::size_t at = static_cast<std::size_t>(ends[2].offset) + 53 + 40;
    corrupt[at] = static_cast<char>(corrupt[at] ^ 0x20);
  }
  std::ofstream(dir + "/corrupt.mcap", std::ios::binary).write(corrupt.data(), static_cast<std::streamsize>(corrupt.size()));
  std::printf("sample.mcap (%s): %llu messages in %u chunks, %zu bytes (records %llu → %llu bytes); cut at %llu bytes (%llu messages before it)\n",
              opt.compression.empty() ? "uncompressed" : opt.compression.c_str(), static_cast<unsigned long long>(w.stats().messages),
              w.stats().chunks, bytes.size(), static_cast<unsigned long long>(w.stats().chunk_bytes_uncompressed),
              static_cast<unsigned long long>(w.stats().chunk_bytes_stored),
              static_cast<unsigned long long>(cut), static_cast<unsigned long long>(ends[2].messages));
  return 0;
}
