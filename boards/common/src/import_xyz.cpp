// XYZ / CSV text: one point per line, x y z first (or the columns a header line names), any further
// columns (intensity, colour) ignored. Separators: a line with a comma is comma-separated, else one with
// a semicolon is semicolon-separated, else whitespace. Lines starting with '#' and blank lines are skipped.
// A first data line whose first field is not a number is a header: its fields name the columns
// (case-insensitive x, y, z; a leading "//" as written by CloudCompare is ignored).
#include "text_scan.hpp"
#include "vf2/board/point_import.hpp"

namespace vf2::board {

namespace {

using detail::quote;

void fields_of(std::string_view line, char& sep, std::vector<std::string_view>& fields) {
  if (line.find(',') != std::string_view::npos) sep = ',';
  else if (line.find(';') != std::string_view::npos) sep = ';';
  else sep = ' ';
  if (sep == ' ') detail::split_ws(line, fields);
  else detail::split_on(line, sep, fields);
}

const char* separator_name(char sep) {
  return sep == ',' ? "comma separated" : sep == ';' ? "semicolon separated" : "whitespace separated";
}

}  // namespace

ImportedCloud import_xyz(std::string_view bytes, const std::string& source, double scale) {
  auto error = [&](std::size_t line, const std::string& what) -> ImportError {
    return ImportError(source + ": line " + std::to_string(line) + ": " + what);
  };
  ImportedCloud cloud;
  detail::LineReader lines(bytes);
  std::size_t column[3] = {0, 1, 2};
  static const char* kAxes[3] = {"x", "y", "z"};
  bool first = true;
  char file_sep = 0;
  // At most one point per line, and a point line has ≥ 6 bytes ("0 0 0\n"): reserving for that (one
  // memchr pass) spares the vector's regrowth copies, and is never more than 2 B per file byte; the
  // reservation is address space only until points are written.
  std::size_t line_count = 1;
  for (const char *at = bytes.data(), *const end = at + bytes.size(); at != end;) {
    const void* newline = std::memchr(at, '\n', static_cast<std::size_t>(end - at));
    if (newline == nullptr) break;
    ++line_count;
    at = static_cast<const char*>(newline) + 1;
  }
  cloud.points.reserve(std::min(line_count, bytes.size() / 6 + 1));
  std::vector<std::string_view> fields;  // reused for every line
  while (auto raw = lines.next()) {
    const std::size_t ln = lines.line();
    const std::string_view line = detail::trim(*raw);
    if (line.empty() || line.front() == '#') continue;
    char sep = ' ';
    fields_of(line, sep, fields);
    if (first) {
      first = false;
      file_sep = sep;
      std::string_view lead = fields.empty() ? std::string_view{} : fields[0];
      if (!detail::parse_double(lead)) {  // a header line naming the columns
        for (std::size_t a = 0; a < 3; ++a) {
          column[a] = fields.size();
          for (std::size_t i = 0; i < fields.size(); ++i) {
            std::string_view name = fields[i];
            while (!name.empty() && name.front() == '/') name.remove_prefix(1);
            if (detail::lower(detail::trim(name)) == kAxes[a]) column[a] = i;
          }
          if (column[a] == fields.size())
            throw error(ln, std::string("the header line names no column ") + kAxes[a] + " (found " + quote(line) + ")");
        }
        continue;
      }
    }
    if (sep != file_sep)
      throw error(ln, std::string("this line is ") + separator_name(sep) + ", the file's first line is " + separator_name(file_sep));
    const std::size_t needed = std::max({column[0], column[1], column[2]}) + 1;
    if (fields.size() < needed)
      throw error(ln, "expected at least " + std::to_string(needed) + " columns (x y z), found " + std::to_string(fields.size()));
    double v[3];
    for (std::size_t a = 0; a < 3; ++a) {
      const std::string_view f = fields[column[a]];
      if (f.empty()) throw error(ln, "column " + std::to_string(column[a] + 1) + " (" + kAxes[a] + ") is empty");
      const auto d = detail::parse_double(f);
      if (!d) throw error(ln, "column " + std::to_string(column[a] + 1) + " (" + kAxes[a] + "): " + quote(f) + " is not a number");
      v[a] = *d;
    }
    const MapPoint p(static_cast<float>(v[0] * scale), static_cast<float>(v[1] * scale), static_cast<float>(v[2] * scale));
    if (p.allFinite()) cloud.points.push_back(p);
    else ++cloud.dropped_non_finite;
  }
  cloud.encoding = std::string("XYZ (") + separator_name(file_sep == 0 ? ' ' : file_sep) + ")";
  return cloud;
}

const char* to_string(CloudFormat f) {
  switch (f) {
    case CloudFormat::Pcd: return "pcd";
    case CloudFormat::Ply: return "ply";
    case CloudFormat::Xyz: return "xyz";
  }
  return "unknown";
}

std::optional<CloudFormat> format_from_path(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return std::nullopt;
  const std::string ext = detail::lower(std::string_view(path).substr(dot + 1));
  if (ext == "pcd") return CloudFormat::Pcd;
  if (ext == "ply") return CloudFormat::Ply;
  if (ext == "xyz" || ext == "txt" || ext == "csv") return CloudFormat::Xyz;
  return std::nullopt;
}

ImportedCloud import_cloud(std::string_view bytes, CloudFormat format, const std::string& source, double scale,
                           const std::string& attribute) {
  switch (format) {
    case CloudFormat::Pcd: return import_pcd(bytes, source, scale, attribute);
    case CloudFormat::Ply: return import_ply(bytes, source, scale, attribute);
    case CloudFormat::Xyz:
      if (!attribute.empty())
        throw ImportError(source + ": XYZ/CSV has no named fields, so no per-point " + attribute +
                          " can be read: use PCD or PLY for labels or intensity");
      return import_xyz(bytes, source, scale);
  }
  throw ImportError(source + ": unknown format");
}

}  // namespace vf2::board
