// Material classes from an imported attribute: label values or intensity bands (point_import.hpp).
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "vf2/board/point_import.hpp"

namespace vf2::board {

namespace {
std::string show(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}
std::string describe(const std::vector<LabelMapping>& m) {
  if (m.empty()) return "0=unknown 1=blast 2=structure 3=restricted (the vf2 class byte)";
  std::string out;
  for (const LabelMapping& l : m) out += (out.empty() ? "" : " ") + show(l.value) + "=" + field::to_string(l.cls);
  return out;
}
}  // namespace

std::vector<field::MaterialClass> classes_from_labels(const ImportedCloud& cloud, const std::string& source,
                                                      const std::vector<LabelMapping>& label_map) {
  if (cloud.attribute.size() != cloud.points.size())
    throw ImportError(source + ": no per-point label was read (" + std::to_string(cloud.attribute.size()) + " values for " +
                      std::to_string(cloud.points.size()) + " points)");
  std::vector<field::MaterialClass> out(cloud.points.size(), field::MaterialClass::Unknown);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double v = cloud.attribute[i];
    bool found = false;
    if (label_map.empty()) {
      if (v == std::floor(v) && v >= 0.0 && v < field::kMaterialClassCount) {
        out[i] = static_cast<field::MaterialClass>(static_cast<int>(v));
        found = true;
      }
    } else {
      for (const LabelMapping& l : label_map)
        if (l.value == v) {
          out[i] = l.cls;
          found = true;
          break;
        }
    }
    if (!found) {
      const std::uint64_t at = i < cloud.file_index.size() ? cloud.file_index[i] : i;
      throw ImportError(source + ": field " + cloud.attribute_name + ": point " + std::to_string(at) + " has label " +
                        show(v) + ", not one of the labels mapped: " + describe(label_map) +
                        " (map it with --label-map VALUE=CLASS)");
    }
  }
  return out;
}

std::vector<field::MaterialClass> classes_from_intensity(const ImportedCloud& cloud, const std::vector<IntensityBand>& bands) {
  for (std::size_t b = 0; b < bands.size(); ++b)
    if (!std::isfinite(bands[b].lo) || !std::isfinite(bands[b].hi) || !(bands[b].lo < bands[b].hi))
      throw std::invalid_argument("intensity band " + std::to_string(b + 1) + " [" + show(bands[b].lo) + ", " +
                                  show(bands[b].hi) + "): expected finite bounds with lo < hi");
  if (cloud.attribute.size() != cloud.points.size())
    throw std::invalid_argument("no per-point intensity was read (" + std::to_string(cloud.attribute.size()) +
                                " values for " + std::to_string(cloud.points.size()) + " points)");
  std::vector<field::MaterialClass> out(cloud.points.size(), field::MaterialClass::Unknown);
  for (std::size_t i = 0; i < out.size(); ++i)
    for (const IntensityBand& b : bands)
      if (cloud.attribute[i] >= b.lo && cloud.attribute[i] < b.hi) {
        out[i] = b.cls;
        break;
      }
  return out;
}

}  // namespace vf2::board
