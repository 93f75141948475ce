// PCD (Point Cloud Data, PCL's format, v0.7): a text header, then ascii, binary or binary_compressed data.
//   header keywords in order: VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA
//   binary: POINTS records of Σ SIZE·COUNT bytes each (point-major), right after the DATA line;
//   binary_compressed: u32 compressed size, u32 uncompressed size, then LZF data that expands to the
//   fields one after the other (field-major: all x, then all y, ...).
#include <bit>
#include <cmath>
#include <cstring>

#include "text_scan.hpp"
#include "vf2/board/lzf.hpp"
#include "vf2/board/point_import.hpp"

namespace vf2::board {

namespace {

using detail::quote;

struct PcdField {
  std::string name;
  std::size_t size = 0;
  char type = 0;
  std::size_t count = 1;
  std::size_t offset = 0;  // within a point record (binary) / first value index (ascii)
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 0, points = 0;
  std::string data;
  std::size_t data_offset = 0;  // first byte after the DATA line
  std::size_t data_line = 0;    // line number of the DATA line
  std::size_t record_bytes = 0;
  std::size_t values_per_point = 0;
  std::size_t xyz[3] = {0, 0, 0};  // field indices of x, y, z
};

class PcdReader {
 public:
  PcdReader(std::string_view bytes, const std::string& source, double scale, const std::string& attribute)
      : bytes_(bytes), source_(source), scale_(scale), attribute_(attribute) {}

  ImportedCloud run() {
    parse_header();
    ImportedCloud cloud;
    cloud.encoding = "PCD " + h_.data;
    cloud.attribute_name = attribute_;
    if (h_.data == "ascii") read_ascii(cloud);
    else if (h_.data == "binary") read_binary(cloud);
    else read_compressed(cloud);
    return cloud;
  }

 private:
  [[noreturn]] void line_error(std::size_t line, const std::string& what) const {
    detail::throw_at_line(source_, line, what);
  }
  [[noreturn]] void byte_error(std::size_t at, const std::string& what) const { detail::throw_at_byte(source_, at, what); }

  void parse_header() {
    detail::LineReader lines(bytes_);
    static const char* kOrder[] = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    int last = -1;
    bool seen[10] = {};
    std::vector<std::string_view> sizes, types, counts;
    std::size_t fields_line = 0;
    std::size_t line_start = 0;  // byte offset of the line being parsed
    while (auto raw = lines.next()) {
      const std::size_t ln = lines.line();
      const std::string_view line = detail::trim(*raw);
      const std::size_t start = line_start;
      line_start = lines.offset();
      if (line.empty() || line.front() == '#') continue;
      // A header line is text: binary bytes mean this is not a PCD header at all (or a corrupt one).
      if (detail::has_binary_bytes(*raw))
        line_error(ln, "binary bytes in the text header at byte " + std::to_string(start) + ": " + quote(*raw) +
                           " (not a PCD file, or a corrupt header)");
      // The file ends inside a header line: a truncated file, whatever the partial line looks like.
      if (!lines.ended_with_newline() && !detail::split_ws(line).empty() && detail::split_ws(line)[0] != "DATA")
        line_error(ln, "the header ends early at byte " + std::to_string(bytes_.size()) + ", inside the line " +
                           quote(line) + " (truncated?)");
      auto tok = detail::split_ws(line);
      const std::string_view key = tok[0];
      int idx = -1;
      for (int k = 0; k < 10; ++k)
        if (key == kOrder[k]) idx = k;
      if (idx < 0)
        line_error(ln, "unknown header keyword " + quote(key) +
                           ", expected one of VERSION FIELDS SIZE TYPE COUNT WIDTH HEIGHT VIEWPOINT POINTS DATA");
      if (seen[idx]) line_error(ln, std::string(kOrder[idx]) + " appears twice");
      if (idx < last) line_error(ln, std::string(kOrder[idx]) + " must come before " + kOrder[last]);
      seen[idx] = true;
      last = idx;
      const std::vector<std::string_view> args(tok.begin() + 1, tok.end());
      const std::string k(key);
      if (k != "VERSION" && k != "VIEWPOINT" && args.empty()) line_error(ln, k + " has no value");
      if (k == "FIELDS") {
        fields_line = ln;
        for (auto a : args) h_.fields.push_back(PcdField{std::string(a)});
      } else if (k == "SIZE" || k == "TYPE" || k == "COUNT") {
        if (!seen[1]) line_error(ln, k + " before FIELDS");
        if (args.size() != h_.fields.size())
          line_error(ln, k + " has " + std::to_string(args.size()) + " entries, FIELDS has " + std::to_string(h_.fields.size()));
        for (std::size_t i = 0; i < args.size(); ++i) {
          PcdField& f = h_.fields[i];
          if (k == "TYPE") {
            if (args[i] != "F" && args[i] != "I" && args[i] != "U")
              line_error(ln, "TYPE " + quote(args[i]) + " of field " + f.name + ": expected F, I or U");
            f.type = args[i][0];
          } else {
            const auto v = detail::parse_u64(args[i]);
            if (!v || *v == 0 || *v > 1'000'000)
              line_error(ln, k + " " + quote(args[i]) + " of field " + f.name + ": expected a positive integer");
            (k == "SIZE" ? f.size : f.count) = static_cast<std::size_t>(*v);
          }
        }
      } else if (k == "WIDTH" || k == "HEIGHT" || k == "POINTS") {
        const auto v = args.size() == 1 ? detail::parse_u64(args[0]) : std::nullopt;
        if (!v) line_error(ln, k + " " + quote(line.substr(k.size())) + ": expected one non-negative integer");
        (k == "WIDTH" ? h_.width : k == "HEIGHT" ? h_.height : h_.points) = *v;
      } else if (k == "VIEWPOINT") {
        if (args.size() != 7) line_error(ln, "VIEWPOINT has " + std::to_string(args.size()) + " values, expected 7 (tx ty tz qw qx qy qz)");
      } else if (k == "DATA") {
        if (args.size() != 1 || (args[0] != "ascii" && args[0] != "binary" && args[0] != "binary_compressed"))
          line_error(ln, "DATA " + quote(line.substr(4)) + ": expected ascii, binary or binary_compressed");
        h_.data = std::string(args[0]);
        h_.data_line = ln;
        h_.data_offset = lines.offset();
        break;
      }
    }
    if (h_.data.empty())
      line_error(lines.line(), "the header ends early at byte " + std::to_string(bytes_.size()) +
                                   " without a DATA line (truncated?)");
    for (int k : {1, 2, 3, 5, 8})
      if (!seen[k]) line_error(h_.data_line, std::string("the header has no ") + kOrder[k] + " line");
    if (!seen[6]) h_.height = 1;
    for (PcdField& f : h_.fields) {
      if (f.type == 'F' && f.size != 4 && f.size != 8)
        line_error(fields_line, "field " + f.name + " is TYPE F with SIZE " + std::to_string(f.size) + ": expected 4 or 8");
      if (f.type != 'F' && f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8)
        line_error(fields_line, "field " + f.name + " has SIZE " + std::to_string(f.size) + ": expected 1, 2, 4 or 8");
      f.offset = h_.record_bytes;
      h_.record_bytes += f.size * f.count;
      h_.values_per_point += f.count;
    }
    static const char* kAxes[3] = {"x", "y", "z"};
    for (std::size_t a = 0; a < 3; ++a) {
      std::size_t found = h_.fields.size();
      for (std::size_t i = 0; i < h_.fields.size(); ++i)
        if (h_.fields[i].name == kAxes[a]) found = i;
      if (found == h_.fields.size())
        line_error(fields_line, std::string("FIELDS has no ") + kAxes[a] + ": a map needs x, y and z");
      const PcdField& f = h_.fields[found];
      if (f.type != 'F' || f.count != 1)
        line_error(fields_line, "field " + f.name + " must be TYPE F with COUNT 1 (found TYPE " + std::string(1, f.type) +
                                    ", COUNT " + std::to_string(f.count) + ")");
      h_.xyz[a] = found;
    }
    if (!attribute_.empty()) {
      attr_ = h_.fields.size();
      std::string names;
      for (std::size_t i = 0; i < h_.fields.size(); ++i) {
        names += (i ? " " : "") + h_.fields[i].name;
        if (h_.fields[i].name == attribute_) attr_ = i;
      }
      if (attr_ == h_.fields.size())
        line_error(fields_line, "FIELDS has no " + attribute_ + " (the fields are: " + names + ")");
      if (h_.fields[attr_].count != 1)
        line_error(fields_line, "field " + attribute_ + " has COUNT " + std::to_string(h_.fields[attr_].count) +
                                    ", expected 1 (one value per point)");
    }
    if (h_.height == 0 || h_.width > UINT64_MAX / h_.height || h_.width * h_.height != h_.points)
      line_error(h_.data_line, "POINTS " + std::to_string(h_.points) + " is not WIDTH × HEIGHT = " + std::to_string(h_.width) +
                                   " × " + std::to_string(h_.height));
  }

  void add(ImportedCloud& cloud, double x, double y, double z, double attr = 0.0, std::uint64_t index = 0) const {
    const MapPoint p(static_cast<float>(x * scale_), static_cast<float>(y * scale_), static_cast<float>(z * scale_));
    if (p.allFinite()) {
      cloud.points.push_back(p);
      if (has_attr()) {
        cloud.attribute.push_back(attr);
        cloud.file_index.push_back(index);
      }
    } else {
      ++cloud.dropped_non_finite;
    }
  }
  bool has_attr() const { return !attribute_.empty(); }

  const PcdField& field(std::size_t axis) const { return h_.fields[h_.xyz[axis]]; }

  // x, y, z are float32 and the scale is 1: `add`'s float → double → × 1 → float is then the identity for
  // every finite value, so the values can be stored as read, without the per-value conversions and
  // push_back (the fast path of binary PCD; the result is the same bit for bit).
  bool float32_as_read() const { return !has_attr() && scale_ == 1.0 && field(0).size == 4 && field(1).size == 4 && field(2).size == 4; }

  // Stores point i = (x[i·stride], y[i·stride], z[i·stride]) (little-endian float32, as PCD) for every
  // point that is finite, in file order, and counts the others — what `add` does.
  void take_float32(ImportedCloud& cloud, const char* x, const char* y, const char* z, std::size_t stride) const {
    static_assert(std::endian::native == std::endian::little, "the float32 fast path reads little-endian bytes");
    const auto n = static_cast<std::size_t>(h_.points);
    cloud.points.resize(n);  // MapPoint's default constructor leaves it uninitialised: no zero-fill
    MapPoint* out = cloud.points.data();
    std::size_t kept = 0;
    for (std::size_t i = 0, at = 0; i < n; ++i, at += stride) {
      float v[3];
      std::memcpy(&v[0], x + at, 4);
      std::memcpy(&v[1], y + at, 4);
      std::memcpy(&v[2], z + at, 4);
      const MapPoint p(v[0], v[1], v[2]);
      if (p.allFinite()) out[kept++] = p;
      else ++cloud.dropped_non_finite;
    }
    cloud.points.resize(kept);
  }

  void read_ascii(ImportedCloud& cloud) {
    detail::LineReader lines(bytes_.substr(h_.data_offset));
    std::uint64_t n = 0;
    std::size_t value_index[3];
    for (std::size_t a = 0; a < 3; ++a) {
      std::size_t vi = 0;
      for (std::size_t i = 0; i < h_.xyz[a]; ++i) vi += h_.fields[i].count;
      value_index[a] = vi;
    }
    while (auto raw = lines.next()) {
      const std::size_t ln = h_.data_line + lines.line();
      const std::string_view line = detail::trim(*raw);
      if (line.empty()) continue;
      if (n == h_.points) line_error(ln, "more data lines than POINTS " + std::to_string(h_.points));
      const auto tok = detail::split_ws(line);
      if (tok.size() != h_.values_per_point)
        line_error(ln, "expected " + std::to_string(h_.values_per_point) + " values per point, found " + std::to_string(tok.size()));
      double v[3];
      for (std::size_t a = 0; a < 3; ++a) {
        const auto d = detail::parse_double(tok[value_index[a]]);
        if (!d) line_error(ln, "field " + h_.fields[h_.xyz[a]].name + ": " + quote(tok[value_index[a]]) + " is not a number");
        v[a] = *d;
      }
      double attr = 0.0;
      if (has_attr()) {
        std::size_t vi = 0;
        for (std::size_t i = 0; i < attr_; ++i) vi += h_.fields[i].count;
        const auto d = detail::parse_double(tok[vi]);
        if (!d) line_error(ln, "field " + attribute_ + ": " + quote(tok[vi]) + " is not a number");
        attr = *d;
      }
      add(cloud, v[0], v[1], v[2], attr, n);
      ++n;
    }
    if (n != h_.points)
      line_error(h_.data_line + lines.line() + 1, "the data ends after " + std::to_string(n) + " of " + std::to_string(h_.points) +
                                                  " points (truncated?)");
  }

  // Checks that `need` bytes exist at `at` in the file and that nothing follows them.
  void expect_exact(std::size_t at, std::uint64_t need, const std::string& what) const {
    const std::size_t have = bytes_.size() - at;
    // Every offset in these messages is a byte of the file (from its start), never one relative to the data.
    if (need > have)
      byte_error(bytes_.size(), "truncated " + what + ": expected " + std::to_string(need) + " bytes from byte " +
                                    std::to_string(at) + " to byte " + std::to_string(at + need) +
                                    ", the file ends at byte " + std::to_string(bytes_.size()) + " (" +
                                    std::to_string(need - have) + " bytes missing)");
    if (need < have)
      byte_error(at + need, std::to_string(have - need) + " unexpected bytes after the " + what);
  }

  std::uint64_t data_bytes() const {
    if (h_.record_bytes != 0 && h_.points > UINT64_MAX / h_.record_bytes)
      line_error(h_.data_line, "POINTS " + std::to_string(h_.points) + " is too large");
    return h_.points * h_.record_bytes;
  }

  void read_binary(ImportedCloud& cloud) {
    const std::uint64_t need = data_bytes();
    expect_exact(h_.data_offset, need, "point data (" + std::to_string(h_.points) + " points × " +
                                           std::to_string(h_.record_bytes) + " bytes)");
    const char* base = bytes_.data() + h_.data_offset;
    if (float32_as_read()) {
      const std::size_t stride = h_.record_bytes;
      take_float32(cloud, base + field(0).offset, base + field(1).offset, base + field(2).offset, stride);
      return;
    }
    cloud.points.reserve(static_cast<std::size_t>(h_.points));  // safe: the bytes exist
    for (std::uint64_t i = 0; i < h_.points; ++i) {
      const char* rec = base + i * h_.record_bytes;
      double v[3];
      for (std::size_t a = 0; a < 3; ++a) {
        const PcdField& f = h_.fields[h_.xyz[a]];
        v[a] = detail::read_scalar_le(rec + f.offset, 'F', f.size);
      }
      const double attr = has_attr() ? detail::read_scalar_le(rec + h_.fields[attr_].offset, h_.fields[attr_].type,
                                                              h_.fields[attr_].size)
                                     : 0.0;
      add(cloud, v[0], v[1], v[2], attr, i);
    }
  }

  void read_compressed(ImportedCloud& cloud) {
    const std::size_t at = h_.data_offset;
    if (bytes_.size() - at < 8)
      byte_error(bytes_.size(), "truncated binary_compressed data: expected the 8-byte size header at byte " + std::to_string(at));
    const auto compressed = static_cast<std::size_t>(detail::read_scalar_le(bytes_.data() + at, 'U', 4));
    const auto uncompressed = static_cast<std::uint64_t>(detail::read_scalar_le(bytes_.data() + at + 4, 'U', 4));
    const std::uint64_t need = data_bytes();
    if (uncompressed != need)
      byte_error(at + 4, "uncompressed size " + std::to_string(uncompressed) + " does not match POINTS " +
                             std::to_string(h_.points) + " × " + std::to_string(h_.record_bytes) + " bytes = " + std::to_string(need));
    expect_exact(at + 8, compressed, "compressed data");
    std::string raw;
    try {
      raw = lzf_decompress(bytes_.substr(at + 8, compressed), static_cast<std::size_t>(uncompressed));
    } catch (const LzfError& e) {
      byte_error(at + 8 + e.offset(), std::string("corrupt compressed data: ") + e.what());
    }
    // Field-major layout: field f occupies POINTS · SIZE · COUNT bytes starting at POINTS · offset.
    if (float32_as_read()) {
      take_float32(cloud, raw.data() + h_.points * field(0).offset, raw.data() + h_.points * field(1).offset,
                   raw.data() + h_.points * field(2).offset, 4);
      return;
    }
    cloud.points.reserve(static_cast<std::size_t>(h_.points));
    for (std::uint64_t i = 0; i < h_.points; ++i) {
      double v[3];
      for (std::size_t a = 0; a < 3; ++a) {
        const PcdField& f = h_.fields[h_.xyz[a]];
        v[a] = detail::read_scalar_le(raw.data() + h_.points * f.offset + i * f.size, 'F', f.size);
      }
      double attr = 0.0;
      if (has_attr()) {
        const PcdField& f = h_.fields[attr_];
        attr = detail::read_scalar_le(raw.data() + h_.points * f.offset + i * f.size, f.type, f.size);
      }
      add(cloud, v[0], v[1], v[2], attr, i);
    }
  }

  std::string_view bytes_;
  const std::string& source_;
  double scale_;
  std::string attribute_;
  std::size_t attr_ = 0;  // field index of the attribute (when asked for)
  PcdHeader h_;
};

}  // namespace

ImportedCloud import_pcd(std::string_view bytes, const std::string& source, double scale, const std::string& attribute) {
  return PcdReader(bytes, source, scale, attribute).run();
}

}  // namespace vf2::board
