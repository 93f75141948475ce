#pragma once
// An MCAP writer (https://mcap.dev/spec, format version 0), written here because Debian 12 packages no
// MCAP library (`apt-cache search mcap`: none) and the format is small: little-endian records
// (opcode u8, length u64, content) between two magics. What it writes:
//
//   magic · Header · [Schema · Channel]… · Chunk · MessageIndex… · … · DataEnd ·
//   Summary: Schema… Channel… Statistics ChunkIndex… · SummaryOffset… · Footer · magic
//
// Chunks are compressed with zstd (Debian's libzstd; the scene JSON shrinks ~10×) or stored as they are
// (compression ""), and a chunk is closed at `chunk_bytes` of uncompressed records so a power cut loses at
// most the open one (every closed chunk is already in the file — a streaming reader recovers the file up
// to the cut). lz4 is not offered: one codec is enough for a recording, and zstd is the one both the MCAP
// tools and Foxglove default to.
// Not real-time: it allocates and writes files; run it on a non-real-time thread.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace vf2::viewer {

struct McapOptions {
  std::string profile;                 // "" = no well-known profile (JSON messages, jsonschema schemas)
  std::string library = "vf2 mcap_writer";
  std::size_t chunk_bytes = 256 * 1024;  // a chunk closes once its records reach this size
  bool chunked = true;                   // false: messages straight in the data section (no indexes)
  bool flush_each_chunk = true;          // fflush after every chunk (a power cut loses at most one chunk)
  std::string compression = "zstd";      // "zstd" or "" (none); see parse_mcap_compression
  int zstd_level = 3;                    // libzstd's default: fast enough for 30 snapshots/s on one core
};

// The command line's and the configuration's name of a chunk compression: "zstd" → "zstd", "none" → "".
// false with `error` naming the value and the choices.
bool parse_mcap_compression(const std::string& name, std::string& compression, std::string& error);

struct McapStats {
  std::uint64_t messages = 0;
  std::uint32_t chunks = 0;
  std::uint16_t schemas = 0;
  std::uint32_t channels = 0;
  std::uint64_t start_ns = 0, end_ns = 0;  // log times of the first and last message
  std::uint64_t chunk_bytes_uncompressed = 0, chunk_bytes_stored = 0;  // the chunks' records before/after compression
  std::map<std::uint16_t, std::uint64_t> per_channel;
};

class McapWriter {
 public:
  McapWriter() = default;
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Creates/truncates `path` and writes the magic and the Header. false with `error` naming the path
  // and the reason.
  bool open(const std::string& path, const McapOptions& options, std::string& error);
  // Ids from 1 (0 is "no schema" in MCAP). Returns 0 when not open.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // One message on a channel added before. false when the file refused it (then error() says why) or
  // the channel is unknown.
  bool write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns, std::string_view data);
  // Closes the open chunk, writes DataEnd, the summary, the footer and the closing magic. false with
  // `error` when any write failed. Idempotent.
  bool close(std::string& error);

  [[nodiscard]] bool is_open() const { return file_ != nullptr; }
  [[nodiscard]] const McapStats& stats() const { return stats_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  // Per closed chunk: the file offset where it and its message indexes end, and how many messages the
  // file holds up to there (what a reader can recover from a file cut at that offset or later).
  struct ChunkEnd {
    std::uint64_t offset, messages;
  };
  [[nodiscard]] const std::vector<ChunkEnd>& chunk_ends() const { return chunk_ends_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;  // channel → MessageIndex offset
    std::uint64_t index_length;
    std::uint64_t size, stored_size;  // uncompressed and as stored
  };
  void emit(const std::string& bytes);  // into the file, counting offsets and the data CRC
  bool flush_chunk();

  std::FILE* file_ = nullptr;
  std::string path_, error_;
  McapOptions opt_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  bool data_section_ = true;
  std::vector<std::string> schema_records_, channel_records_;  // repeated in the summary
  std::map<std::uint16_t, bool> channels_;
  // The open chunk.
  std::string chunk_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // (time, offset)
  std::vector<ChunkIndex> chunk_indexes_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  McapStats stats_;
  std::vector<ChunkEnd> chunk_ends_;
};

}  // namespace vf2::viewer
