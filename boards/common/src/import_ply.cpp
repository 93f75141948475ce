// PLY (Stanford polygon format): "ply", a format line, element/property declarations, "end_header",
// then the elements in declaration order. Supported: ascii 1.0 and binary_little_endian 1.0.
// Only the "vertex" element's x, y, z are imported; elements declared before it are skipped (their
// list properties walked), elements after it (faces, ...) are not read.
#include "text_scan.hpp"
#include "vf2/board/point_import.hpp"

namespace vf2::board {

namespace {

using detail::quote;

struct PlyType {
  char kind = 0;  // 'F', 'I', 'U'
  std::size_t size = 0;
};

std::optional<PlyType> ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return PlyType{'I', 1};
  if (t == "uchar" || t == "uint8") return PlyType{'U', 1};
  if (t == "short" || t == "int16") return PlyType{'I', 2};
  if (t == "ushort" || t == "uint16") return PlyType{'U', 2};
  if (t == "int" || t == "int32") return PlyType{'I', 4};
  if (t == "uint" || t == "uint32") return PlyType{'U', 4};
  if (t == "float" || t == "float32") return PlyType{'F', 4};
  if (t == "double" || t == "float64") return PlyType{'F', 8};
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  PlyType type;
  bool is_list = false;
  PlyType count_type;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;
  std::vector<PlyProperty> props;
};

class PlyReader {
 public:
  PlyReader(std::string_view bytes, const std::string& source, double scale, const std::string& attribute)
      : bytes_(bytes), source_(source), scale_(scale), attribute_(attribute) {}

  ImportedCloud run() {
    parse_header();
    ImportedCloud cloud;
    cloud.encoding = binary_ ? "PLY binary_little_endian" : "PLY ascii";
    cloud.attribute_name = attribute_;
    if (binary_) read_binary(cloud);
    else read_ascii(cloud);
    return cloud;
  }

 private:
  [[noreturn]] void line_error(std::size_t line, const std::string& what) const {
    detail::throw_at_line(source_, line, what);
  }
  [[noreturn]] void byte_error(std::size_t at, const std::string& what) const { detail::throw_at_byte(source_, at, what); }

  void parse_header() {
    detail::LineReader lines(bytes_);
    auto first = lines.next();
    if (!first || *first != "ply") line_error(1, "expected \"ply\" as the first line (not a PLY file)");
    bool have_format = false;
    bool ended = false;
    while (auto raw = lines.next()) {
      const std::size_t ln = lines.line();
      const auto tok = detail::split_ws(*raw);
      if (tok.empty()) line_error(ln, "empty header line");
      const std::string_view key = tok[0];
      if (key == "comment" || key == "obj_info") continue;
      if (key == "end_header") {
        ended = true;
        header_end_line_ = ln;
        data_offset_ = lines.offset();
        break;
      }
      if (key == "format") {
        if (have_format) line_error(ln, "format appears twice");
        if (tok.size() != 3 || tok[2] != "1.0") line_error(ln, "expected \"format <encoding> 1.0\"");
        if (tok[1] == "ascii") binary_ = false;
        else if (tok[1] == "binary_little_endian") binary_ = true;
        else if (tok[1] == "binary_big_endian") line_error(ln, "binary_big_endian PLY is not supported: convert to ascii or binary_little_endian");
        else line_error(ln, "unknown format " + quote(tok[1]) + ", expected ascii or binary_little_endian");
        have_format = true;
      } else if (key == "element") {
        if (!have_format) line_error(ln, "element before the format line");
        const auto n = tok.size() == 3 ? detail::parse_u64(tok[2]) : std::nullopt;
        if (!n) line_error(ln, "expected \"element <name> <count>\"");
        elements_.push_back(PlyElement{std::string(tok[1]), *n, ln, {}});
      } else if (key == "property") {
        if (elements_.empty()) line_error(ln, "property before any element");
        PlyProperty p;
        if (tok.size() == 5 && tok[1] == "list") {
          const auto ct = ply_type(tok[2]);
          const auto it = ply_type(tok[3]);
          if (!ct || ct->kind == 'F') line_error(ln, "list count type " + quote(tok[2]) + " must be an integer type");
          if (!it) line_error(ln, "unknown property type " + quote(tok[3]));
          p = PlyProperty{std::string(tok[4]), *it, true, *ct};
        } else if (tok.size() == 3) {
          const auto t = ply_type(tok[1]);
          if (!t) line_error(ln, "unknown property type " + quote(tok[1]));
          p = PlyProperty{std::string(tok[2]), *t, false, {}};
        } else {
          line_error(ln, "expected \"property <type> <name>\" or \"property list <count type> <type> <name>\"");
        }
        elements_.back().props.push_back(p);
      } else {
        line_error(ln, "unknown header keyword " + quote(key));
      }
    }
    if (!ended) line_error(lines.line(), "the header ends without end_header");
    if (!have_format) line_error(header_end_line_, "the header has no format line");
    vertex_ = elements_.size();
    for (std::size_t e = 0; e < elements_.size(); ++e)
      if (elements_[e].name == "vertex") vertex_ = e;
    if (vertex_ == elements_.size()) line_error(header_end_line_, "the header declares no vertex element");
    const PlyElement& v = elements_[vertex_];
    static const char* kAxes[3] = {"x", "y", "z"};
    for (std::size_t a = 0; a < 3; ++a) {
      xyz_[a] = v.props.size();
      for (std::size_t i = 0; i < v.props.size(); ++i)
        if (v.props[i].name == kAxes[a]) xyz_[a] = i;
      if (xyz_[a] == v.props.size())
        line_error(v.line, std::string("the vertex element has no property ") + kAxes[a] + ": a map needs x, y and z");
      if (v.props[xyz_[a]].is_list) line_error(v.line, std::string("vertex property ") + kAxes[a] + " is a list, expected a scalar");
    }
    if (!attribute_.empty()) {
      attr_ = v.props.size();
      std::string names;
      for (std::size_t i = 0; i < v.props.size(); ++i) {
        names += (i ? " " : "") + v.props[i].name;
        if (v.props[i].name == attribute_) attr_ = i;
      }
      if (attr_ == v.props.size())
        line_error(v.line, "the vertex element has no property " + attribute_ + " (its properties are: " + names + ")");
      if (v.props[attr_].is_list) line_error(v.line, "vertex property " + attribute_ + " is a list, expected a scalar");
    }
  }

  void add(ImportedCloud& cloud, const double (&v)[3], double attr, std::uint64_t index) const {
    const MapPoint p(static_cast<float>(v[0] * scale_), static_cast<float>(v[1] * scale_), static_cast<float>(v[2] * scale_));
    if (p.allFinite()) {
      cloud.points.push_back(p);
      if (!attribute_.empty()) {
        cloud.attribute.push_back(attr);
        cloud.file_index.push_back(index);
      }
    } else {
      ++cloud.dropped_non_finite;
    }
  }

  void read_ascii(ImportedCloud& cloud) {
    detail::LineReader lines(bytes_.substr(data_offset_));
    for (std::size_t e = 0; e <= vertex_; ++e) {
      const PlyElement& el = elements_[e];
      for (std::uint64_t item = 0; item < el.count; ++item) {
        std::optional<std::string_view> raw;
        do {
          raw = lines.next();
        } while (raw && detail::trim(*raw).empty());
        const std::size_t ln = header_end_line_ + lines.line() + (raw ? 0 : 1);
        if (!raw)
          line_error(ln, "the data ends after " + std::to_string(item) + " of " + std::to_string(el.count) + " " + el.name +
                             " lines (truncated?)");
        if (e != vertex_) continue;  // skipped element: one item per line
        const auto tok = detail::split_ws(*raw);
        std::size_t t = 0;
        double v[3] = {0, 0, 0};
        double attr = 0.0;
        for (std::size_t pi = 0; pi < el.props.size(); ++pi) {
          const PlyProperty& p = el.props[pi];
          if (t >= tok.size())
            line_error(ln, "vertex " + std::to_string(item) + " ends before property " + p.name);
          if (p.is_list) {
            const auto n = detail::parse_u64(tok[t]);
            if (!n) line_error(ln, "list count of " + p.name + ": " + quote(tok[t]) + " is not a non-negative integer");
            if (*n > tok.size() - t - 1) line_error(ln, "vertex " + std::to_string(item) + " ends inside list " + p.name);
            t += 1 + static_cast<std::size_t>(*n);
            continue;
          }
          for (std::size_t a = 0; a < 3; ++a)
            if (pi == xyz_[a]) {
              const auto d = detail::parse_double(tok[t]);
              if (!d) line_error(ln, "vertex " + std::to_string(item) + " property " + p.name + ": " + quote(tok[t]) + " is not a number");
              v[a] = *d;
            }
          if (!attribute_.empty() && pi == attr_) {
            const auto d = detail::parse_double(tok[t]);
            if (!d) line_error(ln, "vertex " + std::to_string(item) + " property " + p.name + ": " + quote(tok[t]) + " is not a number");
            attr = *d;
          }
          ++t;
        }
        if (t != tok.size())
          line_error(ln, "vertex " + std::to_string(item) + ": expected " + std::to_string(t) + " values, found " +
                             std::to_string(tok.size()));
        add(cloud, v, attr, item);
      }
    }
  }

  void read_binary(ImportedCloud& cloud) {
    std::size_t at = data_offset_;
    for (std::size_t e = 0; e <= vertex_; ++e) {
      const PlyElement& el = elements_[e];
      for (std::uint64_t item = 0; item < el.count; ++item) {
        double v[3] = {0, 0, 0};
        double attr = 0.0;
        for (std::size_t pi = 0; pi < el.props.size(); ++pi) {
          const PlyProperty& p = el.props[pi];
          auto need = [&](std::size_t n, const std::string& what) {
            if (n > bytes_.size() - at)
              byte_error(bytes_.size(), "truncated data: " + el.name + " " + std::to_string(item) + " of " +
                                            std::to_string(el.count) + " needs " + std::to_string(n) + " more bytes for " +
                                            what + " at byte " + std::to_string(at) + ", the file ends");
          };
          if (p.is_list) {
            need(p.count_type.size, "the count of list " + p.name);
            const double n = detail::read_scalar_le(bytes_.data() + at, p.count_type.kind, p.count_type.size);
            if (n < 0) byte_error(at, "list " + p.name + " has a negative count");
            at += p.count_type.size;
            const auto items = static_cast<std::uint64_t>(n);
            if (items > (bytes_.size() - at) / p.type.size) need(bytes_.size() - at + 1, "list " + p.name);
            at += static_cast<std::size_t>(items) * p.type.size;
            continue;
          }
          need(p.type.size, "property " + p.name);
          for (std::size_t a = 0; a < 3; ++a)
            if (e == vertex_ && pi == xyz_[a]) v[a] = detail::read_scalar_le(bytes_.data() + at, p.type.kind, p.type.size);
          if (e == vertex_ && !attribute_.empty() && pi == attr_)
            attr = detail::read_scalar_le(bytes_.data() + at, p.type.kind, p.type.size);
          at += p.type.size;
        }
        if (e == vertex_) add(cloud, v, attr, item);
      }
    }
  }

  std::string_view bytes_;
  const std::string& source_;
  double scale_;
  std::string attribute_;
  std::size_t attr_ = 0;  // vertex property index of the attribute (when asked for)
  bool binary_ = false;
  std::vector<PlyElement> elements_;
  std::size_t vertex_ = 0;
  std::size_t xyz_[3] = {0, 0, 0};
  std::size_t header_end_line_ = 0;
  std::size_t data_offset_ = 0;
};

}  // namespace

ImportedCloud import_ply(std::string_view bytes, const std::string& source, double scale, const std::string& attribute) {
  return PlyReader(bytes, source, scale, attribute).run();
}

}  // namespace vf2::board
