#include "vf2/viewer/mcap_writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>

namespace vf2::viewer {

namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian primitives of the spec.
void u8(std::string& s, std::uint8_t v) { s.push_back(static_cast<char>(v)); }
void u16(std::string& s, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void str(std::string& s, std::string_view v) {
  u32(s, static_cast<std::uint32_t>(v.size()));
  s.append(v);
}
// opcode, u64 length, content.
std::string record(std::uint8_t op, const std::string& content) {
  std::string r;
  r.reserve(9 + content.size());
  u8(r, op);
  u64(r, content.size());
  r += content;
  return r;
}
std::uint32_t crc(std::uint32_t c, const std::string& bytes) {
  return static_cast<std::uint32_t>(
      crc32(c, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

bool parse_mcap_compression(const std::string& name, std::string& compression, std::string& error) {
  if (name == "zstd") {
    compression = "zstd";
    return true;
  }
  if (name == "none") {
    compression.clear();
    return true;
  }
  error = "MCAP chunk compression \"" + name + "\" is not one of zstd, none";
  return false;
}

McapWriter::~McapWriter() {
  std::string ignored;
  (void)close(ignored);
}

bool McapWriter::open(const std::string& path, const McapOptions& options, std::string& error) {
  if (file_ != nullptr) {
    error = "MCAP writer: " + path_ + " is still open";
    return false;
  }
  if (!options.compression.empty() && options.compression != "zstd") {
    error = "MCAP writer: chunk compression \"" + options.compression + "\" is not one of zstd, \"\" (none)";
    return false;
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error = "cannot create the MCAP file " + path + ": " + std::strerror(errno);
    return false;
  }
  path_ = path;
  opt_ = options;
  error_.clear();
  offset_ = 0;
  data_crc_ = 0;
  data_section_ = true;
  stats_ = {};
  chunk_ends_.clear();
  emit(std::string(kMagic, sizeof kMagic));
  std::string h;
  str(h, opt_.profile);
  str(h, opt_.library);
  emit(record(kHeader, h));
  if (!error_.empty()) {
    error = error_;
    return false;
  }
  return true;
}

void McapWriter::emit(const std::string& bytes) {
  if (file_ == nullptr) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() && error_.empty())
    error_ = "writing the MCAP file " + path_ + " failed: " + std::strerror(errno);
  if (data_section_) data_crc_ = crc(data_crc_, bytes);
  offset_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (file_ == nullptr) return 0;
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string c;
  u16(c, id);
  str(c, name);
  str(c, encoding);
  str(c, data);  // bytes: u32 length + data, the same layout as a string
  schema_records_.push_back(record(kSchema, c));
  emit(schema_records_.back());
  stats_.schemas = static_cast<std::uint16_t>(schema_records_.size());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (file_ == nullptr) return 0;
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  std::string c;
  u16(c, id);
  u16(c, schema_id);
  str(c, topic);
  str(c, message_encoding);
  std::string m;
  for (const auto& [k, v] : metadata) {
    str(m, k);
    str(m, v);
  }
  str(c, m);  // map: u32 byte length + entries
  channel_records_.push_back(record(kChannel, c));
  emit(channel_records_.back());
  channels_[id] = true;
  stats_.channels = static_cast<std::uint32_t>(channel_records_.size());
  return id;
}

bool McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                       std::string_view data) {
  if (file_ == nullptr || channels_.count(channel_id) == 0) return false;
  std::string c;
  u16(c, channel_id);
  u32(c, sequence_[channel_id]++);
  u64(c, log_time_ns);
  u64(c, publish_time_ns);
  c.append(data);
  const std::string rec = record(kMessage, c);
  if (stats_.messages == 0 || log_time_ns < stats_.start_ns) stats_.start_ns = log_time_ns;
  if (stats_.messages == 0 || log_time_ns > stats_.end_ns) stats_.end_ns = log_time_ns;
  ++stats_.messages;
  ++stats_.per_channel[channel_id];
  if (!opt_.chunked) {
    emit(rec);
    return error_.empty();
  }
  if (!chunk_has_messages_ || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (!chunk_has_messages_ || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  chunk_has_messages_ = true;
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());  // offset inside the chunk's records
  chunk_ += rec;
  if (chunk_.size() >= opt_.chunk_bytes) return flush_chunk();
  return error_.empty();
}

bool McapWriter::flush_chunk() {
  if (!chunk_has_messages_) return error_.empty();
  ChunkIndex ci{};
  ci.start_ns = chunk_start_ns_;
  ci.end_ns = chunk_end_ns_;
  ci.offset = offset_;
  std::string stored;
  if (opt_.compression == "zstd") {
    stored.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(stored.data(), stored.size(), chunk_.data(), chunk_.size(), opt_.zstd_level);
    if (ZSTD_isError(n) != 0) {
      if (error_.empty()) error_ = "compressing an MCAP chunk of " + path_ + " (zstd) failed: " + ZSTD_getErrorName(n);
      return false;
    }
    stored.resize(n);
  }
  const std::string& records = opt_.compression.empty() ? chunk_ : stored;
  std::string c;
  u64(c, chunk_start_ns_);
  u64(c, chunk_end_ns_);
  u64(c, chunk_.size());                     // uncompressed size
  u32(c, crc(0, chunk_));                    // CRC-32 of the uncompressed records
  str(c, opt_.compression);                  // "" (none) or "zstd"
  u64(c, records.size());                    // records: u64 length + bytes (as stored)
  c += records;
  const std::string rec = record(kChunk, c);
  ci.length = rec.size();
  ci.size = chunk_.size();
  ci.stored_size = records.size();
  stats_.chunk_bytes_uncompressed += chunk_.size();
  stats_.chunk_bytes_stored += records.size();
  emit(rec);
  const std::uint64_t index_start = offset_;
  for (const auto& [ch, entries] : chunk_index_) {
    std::string m;
    u16(m, ch);
    std::string arr;
    for (const auto& [t, off] : entries) {
      u64(arr, t);
      u64(arr, off);
    }
    str(m, arr);  // array: u32 byte length + elements
    ci.index_offsets.emplace_back(ch, offset_);
    emit(record(kMessageIndex, m));
  }
  ci.index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunks;
  chunk_ends_.push_back({offset_, stats_.messages});
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  if (opt_.flush_each_chunk && file_ != nullptr && std::fflush(file_) != 0 && error_.empty())
    error_ = "writing the MCAP file " + path_ + " failed: " + std::strerror(errno);
  return error_.empty();
}

bool McapWriter::close(std::string& error) {
  if (file_ == nullptr) {
    error = error_;
    return error_.empty();
  }
  (void)flush_chunk();
  std::string de;
  u32(de, data_crc_);
  const std::string data_end = record(kDataEnd, de);
  data_section_ = false;
  emit(data_end);

  // The summary: one group per record type, each located by a SummaryOffset.
  const std::uint64_t summary_start = offset_;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  std::uint32_t summary_crc = 0;
  auto summary_emit = [&](const std::string& bytes) {
    summary_crc = crc(summary_crc, bytes);
    emit(bytes);
  };
  auto group = [&](std::uint8_t op, const std::vector<std::string>& recs) {
    if (recs.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& r : recs) summary_emit(r);
    groups.push_back({op, start, offset_ - start});
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  std::string st;
  u64(st, stats_.messages);
  u16(st, stats_.schemas);
  u32(st, stats_.channels);
  u32(st, 0);  // attachments
  u32(st, 0);  // metadata
  u32(st, stats_.chunks);
  u64(st, stats_.start_ns);
  u64(st, stats_.end_ns);
  std::string counts;
  for (const auto& [ch, n] : stats_.per_channel) {
    u16(counts, ch);
    u64(counts, n);
  }
  str(st, counts);
  group(kStatistics, {record(kStatistics, st)});
  std::vector<std::string> cis;
  for (const ChunkIndex& ci : chunk_indexes_) {
    std::string c;
    u64(c, ci.start_ns);
    u64(c, ci.end_ns);
    u64(c, ci.offset);
    u64(c, ci.length);
    std::string offs;
    for (const auto& [ch, off] : ci.index_offsets) {
      u16(offs, ch);
      u64(offs, off);
    }
    str(c, offs);
    u64(c, ci.index_length);
    str(c, opt_.compression);
    u64(c, ci.stored_size);  // compressed size
    u64(c, ci.size);         // uncompressed size
    cis.push_back(record(kChunkIndex, c));
  }
  group(kChunkIndex, cis);
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    std::string c;
    u8(c, g.op);
    u64(c, g.start);
    u64(c, g.length);
    summary_emit(record(kSummaryOffset, c));
  }
  // Footer: its CRC covers the summary and summary-offset sections and the footer up to the CRC itself.
  std::string f;
  u8(f, kFooter);
  u64(f, 8 + 8 + 4);
  u64(f, summary_start);
  u64(f, summary_offset_start);
  summary_crc = crc(summary_crc, f);
  u32(f, summary_crc);
  emit(f);
  emit(std::string(kMagic, sizeof kMagic));
  if (std::fclose(file_) != 0 && error_.empty()) error_ = "closing the MCAP file " + path_ + " failed: " + std::strerror(errno);
  file_ = nullptr;
  error = error_;
  return error_.empty();
}

}  // namespace vf2::viewer
