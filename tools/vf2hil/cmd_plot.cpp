// vf2hil plot PATH [--out DIR]: the plots of a HIL run (plots/plot_run.py) from a recording made on site.
//   PATH = a session folder of the daemon (DIR/session-<time>/ with summary.json): the telemetry segments
//          that session wrote ("telemetry_segments", in the telemetry folder "telemetry_dir");
//   PATH = the telemetry folder itself (DIR/ with index): every segment the index lists, oldest first;
//   PATH = a run folder with telemetry.csv or telemetry.csv.gz (a vf2d --board sim or vf2hil run).
// Segments may have been compressed after the fact (telemetry-NNNNNN.csv.gz instead of .csv). They are
// joined into OUT/telemetry.csv (the header once, the comment lines dropped; OUT defaults to PATH), and
// plot_run.py draws it. Exit 0 plotted, 1 the recording is unreadable or a plot failed, 2 usage.
// Why vf2hil and not vf2ctl: the plots, their script and its install location are vf2hil's already.
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hil_commands.hpp"
#include "vf2/board/telemetry_files.hpp"

namespace vf2hil {
namespace {

namespace fs = std::filesystem;

// The whole of a file, plain or gzip (zlib reads both).
bool read_maybe_gz(const fs::path& p, std::string& out, std::string& error) {
  gzFile f = gzopen(p.c_str(), "rb");
  if (f == nullptr) {
    error = "cannot open " + p.string();
    return false;
  }
  out.clear();
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  const bool ok = n == 0;
  int zerr = Z_OK;
  const char* msg = gzerror(f, &zerr);
  gzclose(f);
  if (!ok) error = p.string() + ": " + (msg != nullptr ? msg : "read error");
  return ok;
}

// The segment file of an index entry: as written, or compressed afterwards.
fs::path segment_file(const fs::path& dir, const std::string& name) {
  const fs::path plain = dir / name;
  if (fs::exists(plain)) return plain;
  const fs::path gz = dir / (name + ".gz");
  return fs::exists(gz) ? gz : plain;
}

struct Recording {
  std::vector<fs::path> files;  // in time order
  std::string what;             // for the messages
};

bool find_recording(const fs::path& path, Recording& rec, std::string& error) {
  if (fs::exists(path / "summary.json")) {
    std::ifstream in(path / "summary.json");
    nlohmann::json j;
    try {
      in >> j;
    } catch (const std::exception& e) {
      error = (path / "summary.json").string() + ": not JSON (" + e.what() + ")";
      return false;
    }
    if (j.contains("telemetry_segments") && j["telemetry_segments"].is_array()) {
      // A daemon session: its segments live in the telemetry folder (by default the session's parent).
      // A relative [telemetry] dir (or a recording copied elsewhere) is found beside the session.
      fs::path dir = j.contains("telemetry_dir") && j["telemetry_dir"].is_string()
                         ? fs::path(j["telemetry_dir"].get<std::string>())
                         : fs::path();
      if (dir.empty() || !fs::exists(dir / "index")) {
        fs::path here = fs::absolute(path).lexically_normal();
        if (!here.has_filename()) here = here.parent_path();  // "session-x/"
        dir = here.parent_path();
      }
      for (const auto& s : j["telemetry_segments"]) {
        if (!s.is_string()) continue;
        rec.files.push_back(segment_file(dir, s.get<std::string>()));
      }
      rec.what = "session " + path.string() + " (" + std::to_string(rec.files.size()) + " segments in " + dir.string() + ")";
      if (rec.files.empty()) {
        error = rec.what + ": the session recorded no telemetry segment (it ended before the first was written?)";
        return false;
      }
      return true;
    }
  }
  if (fs::exists(path / "index")) {
    std::string text;
    if (!read_maybe_gz(path / "index", text, error)) return false;
    std::uint64_t next = 0;
    const auto segs = vf2::board::RotatingTelemetryFiles::parse_index(text, next, error);
    if (!error.empty()) {
      error = (path / "index").string() + ": " + error;
      return false;
    }
    for (const auto& s : segs) rec.files.push_back(segment_file(path, s.name));
    rec.what = "telemetry folder " + path.string() + " (" + std::to_string(rec.files.size()) + " segments)";
    if (rec.files.empty()) {
      error = rec.what + ": the index lists no segment";
      return false;
    }
    return true;
  }
  for (const char* name : {"telemetry.csv", "telemetry.csv.gz"}) {
    if (fs::exists(path / name)) {
      rec.files.push_back(path / name);
      rec.what = (path / name).string();
      return true;
    }
  }
  error = path.string() + ": no recording here (expected a session folder with summary.json, a telemetry folder "
          "with index, or telemetry.csv[.gz])";
  return false;
}

// Joins the files into one CSV: the first header, then every row; comment lines (footers) dropped.
// A segment with another header is a different recording: refused, naming it.
bool join(const Recording& rec, const fs::path& out_csv, std::uint64_t& rows, std::string& error) {
  std::string header;
  std::ofstream out(out_csv, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = "cannot write " + out_csv.string();
    return false;
  }
  rows = 0;
  for (const fs::path& f : rec.files) {
    std::string text;
    if (!read_maybe_gz(f, text, error)) {
      error += " (a segment of " + rec.what + " is missing: deleted by the rotation?)";
      return false;
    }
    std::istringstream lines(text);
    std::string line;
    bool first = true;
    while (std::getline(lines, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (first) {
        first = false;
        if (header.empty()) {
          header = line;
          out << line << "\n";
        } else if (line != header) {
          error = f.string() + ": its CSV header differs from the first segment's: not the same recording";
          return false;
        }
        continue;
      }
      out << line << "\n";
      ++rows;
    }
  }
  out.close();
  if (!out) {
    error = "writing " + out_csv.string() + " failed";
    return false;
  }
  return true;
}

int run_plot(const std::string& path_arg, const std::string& out_arg) {
  const fs::path path(path_arg);
  Recording rec;
  std::string error;
  if (!find_recording(path, rec, error)) {
    std::fprintf(stderr, "vf2hil plot: %s\n", error.c_str());
    return 1;
  }
  const fs::path out = out_arg.empty() ? path : fs::path(out_arg);
  std::error_code ec;
  fs::create_directories(out, ec);
  const fs::path csv = out / "telemetry.csv";
  const bool in_place = rec.files.size() == 1 && fs::equivalent(rec.files[0], csv, ec);
  std::uint64_t rows = 0;
  if (!in_place) {
    if (!join(rec, csv, rows, error)) {
      std::fprintf(stderr, "vf2hil plot: %s\n", error.c_str());
      return 1;
    }
    std::printf("vf2hil plot: %s: %llu rows joined into %s\n", rec.what.c_str(), static_cast<unsigned long long>(rows),
                csv.string().c_str());
    if (rows == 0) {
      std::fprintf(stderr, "vf2hil plot: %s holds no telemetry row: nothing to plot\n", rec.what.c_str());
      return 1;
    }
  }
  if (!make_plots({out.string()})) return 1;
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(out, ec))
    if (e.path().extension() == ".png") ++pngs;
  std::printf("vf2hil plot: %d PNG(s) in %s\n", pngs, out.string().c_str());
  return pngs > 0 ? 0 : 1;
}

const Registrar plot_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("plot", "the HIL run's plots from a site recording (session folder, telemetry folder or run folder)");
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("PATH", *path, "session-<time>/ of vf2d --board bridge_pc, its telemetry folder, or a run folder")->required();
  cmd->add_option("--out", *out, "where telemetry.csv and the PNGs go (default: PATH)");
  cmd->callback([=, &exit_code] { exit_code = run_plot(*path, *out); });
});

}  // namespace
}  // namespace vf2hil
