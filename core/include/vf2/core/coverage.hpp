#pragma once
// Blasting coverage of the `blast` surface (issue 20): how much of the steel to blast has received its
// dwell, where it has not, and where it got far too much.
//
// Model (ours; the thesis has no coverage model, only the stream as the prismatic J7, Table 3.1):
//  * The jet is a cone from the nozzle exit (spot − q7·n_e) along n_e with full angle `spread`; its
//    footprint at the spot is a disc of radius r = q7·tan(spread/2) (q7 = the stream length).
//  * The blast surface is the map's `blast` points, binned into cubic voxels of side `voxel`; a voxel's
//    centre is the mean of its points. A voxel is in the footprint when its centre lies inside the cone
//    and within ±`depth` of the spot along the stream (so only the surface the spot is on is blasted,
//    not steel behind it).
//  * While the valve is open (the gated valve output, as written to the wire) the footprint's voxels
//    each receive dt/(π r²): the nozzle's blast time spread evenly over the footprint's area, so a
//    voxel's dwell is in s/m² (blast seconds per square metre), the unit of a blasting rate's inverse.
//    A voxel is blasted when its dwell ≥ `target_dwell`, over-blasted when > over_blast_factor × target.
//
// Storage: `load` (init time, off the control thread) allocates for the points it is given; `step`
// never allocates, visits at most the voxels of 2×2×2 coarse cells (`max_voxels_per_step()`, known after
// load) and keeps the blasted / over-blasted counts incrementally. `report` (off the control thread:
// the largest unblasted patch is a connected-component search) allocates nothing either.
//
// The live view (issue 20): each voxel also has a status byte (CoverageStatus) in a relaxed atomic, written
// by `step` only for the footprint's voxels and only when the class changes (at most three stores per
// voxel in a whole job: untouched → under target → blasted → over-blasted), read by any thread at any time
// (`status`). A reader sees each byte either before or after a change, never torn; the classes only rise,
// so a reader's picture is never ahead of the dwell and never older than its read. `status_changes()`
// counts the changes (release), so a reader re-reads only when something changed. The centres are
// written once by `load` and constant after it: publish the map to readers only after load.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "vf2/core/types.hpp"

namespace vf2 {

struct CoverageConfig {
  bool enabled = true;
  double spread = 20.0 * kDegToRad;  // rad, the jet's full cone angle
  double target_dwell = 300.0;       // s/m², the dwell a voxel needs to count as blasted (≈ 12 m²/h)
  double voxel = 0.025;              // m, side of a coverage voxel
  double depth = 0.03;               // m, the footprint's band along the stream around the spot
  double over_blast_factor = 3.0;    // dwell > factor × target = over-blasted
  double max_stream_length = 0.5;    // m, the longest q7 (sizes the coarse cells: Table 3.1's 500 mm)
  std::size_t max_voxels = 200'000;  // capacity (refused above it at load)
};

// Empty when the configuration is usable, else what is wrong with the numbers (init-time check).
[[nodiscard]] std::string check_coverage_config(const CoverageConfig& c);

struct CoverageLoadReport {
  Status status = Status::Ok;
  std::size_t points = 0;  // blast points offered
  std::size_t voxels = 0;  // coverage voxels built from them
  std::string message;     // empty on success, else with the numbers
};

// One step's effect.
struct CoverageTick {
  Status status = Status::Ok;   // NonFiniteInput: nothing accumulated
  bool blasting = false;        // the valve was open and the footprint was computed
  double footprint_radius = 0;  // m
  std::uint32_t voxels_hit = 0; // voxels inside the footprint this tick
  std::uint32_t visited = 0;    // voxels whose centre was tested
};

// Off-line figures over all voxels, or those whose centre lies inside a box (a selected region).
struct CoverageReport {
  std::size_t voxels = 0;             // in the region
  std::size_t blasted = 0;            // dwell ≥ target
  std::size_t over_blasted = 0;       // dwell > factor × target
  std::size_t largest_unblasted = 0;  // voxels of the largest 26-connected set of unblasted voxels
  double voxel_area = 0;              // m², voxel² (the surface a voxel of a plane stands for)
  double max_dwell = 0;               // s/m²
  Vec3 largest_unblasted_centre = Vec3::Zero();  // mean of that patch's voxel centres (m)
  [[nodiscard]] double coverage_percent() const { return voxels ? 100.0 * static_cast<double>(blasted) / static_cast<double>(voxels) : 0.0; }
  [[nodiscard]] double over_blast_percent() const { return voxels ? 100.0 * static_cast<double>(over_blasted) / static_cast<double>(voxels) : 0.0; }
  [[nodiscard]] double largest_unblasted_area() const { return static_cast<double>(largest_unblasted) * voxel_area; }
};

// What a voxel looks like to the operator (the view's colour), by its dwell against the target.
enum class CoverageStatus : std::uint8_t {
  Untouched = 0,    // dwell 0: never in the footprint with the valve open
  UnderTarget = 1,  // 0 < dwell < target
  Blasted = 2,      // target ≤ dwell ≤ factor × target
  OverBlasted = 3,  // dwell > factor × target
};

class CoverageMap {
 public:
  // Throws std::invalid_argument (init time) with check_coverage_config's message.
  explicit CoverageMap(const CoverageConfig& config);
  CoverageMap(const CoverageMap&) = delete;
  CoverageMap& operator=(const CoverageMap&) = delete;
  ~CoverageMap();

  // Builds the voxels from the blast points (non-finite points are skipped); every dwell 0. Init time:
  // allocates. More voxels than max_voxels → CapacityExceeded, map left empty.
  CoverageLoadReport load(std::span<const MapPoint> blast_points);
  // Dwell back to 0 (a new job on the same map). No allocation.
  void reset();

  // One control tick: the spot ⁰p_e, the stream direction n_e (unit, toward the surface), the stream
  // length q7, whether the valve is open on the output, the tick's dt. Hot path: no allocation, bounded.
  CoverageTick step(const Vec3& spot, const Vec3& direction, double stream_length, bool valve_open, double dt);

  [[nodiscard]] double footprint_radius(double stream_length) const { return stream_length * tan_half_; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t blasted() const { return blasted_; }
  [[nodiscard]] std::size_t over_blasted() const { return over_; }
  // Blasted fraction of all voxels, 0..1 (NaN when the map is empty: nothing to blast is not 0 %).
  [[nodiscard]] double coverage_fraction() const;
  [[nodiscard]] double blast_seconds() const { return blast_seconds_; }
  [[nodiscard]] std::size_t max_voxels_per_step() const { return max_per_step_; }
  [[nodiscard]] Vec3 voxel_centre(std::size_t i) const { return centres_[i]; }
  [[nodiscard]] double dwell(std::size_t i) const { return dwell_[i]; }
  // Any thread, any time (after load): voxel i's class, as the last step left it.
  [[nodiscard]] CoverageStatus status(std::size_t i) const {
    return static_cast<CoverageStatus>(status_[i].load(std::memory_order_relaxed));
  }
  // Any thread: how many status bytes step (or reset) has changed so far (acquire: the bytes it counts are visible).
  [[nodiscard]] std::uint64_t status_changes() const { return status_changes_.load(std::memory_order_acquire); }
  // Whether step keeps the status bytes (default on). Off only to measure what they cost (vf2bench coverage).
  void set_status_publishing(bool on) { publish_status_ = on; }
  [[nodiscard]] const CoverageConfig& config() const { return cfg_; }

  // The figures over every voxel, or over the voxels whose centre lies in [lo, hi]. O(voxels · 26 · log
  // voxels), no allocation (buffers sized at load). Not concurrently with step (it reads the dwell that
  // step writes, and uses one search buffer): after the run, or on the thread that steps.
  [[nodiscard]] CoverageReport report() const;
  [[nodiscard]] CoverageReport report(const Vec3& lo, const Vec3& hi) const;

 private:
  [[nodiscard]] std::uint64_t cell_key(std::int64_t ci, std::int64_t cj, std::int64_t ck) const;
  [[nodiscard]] bool find_cell(std::uint64_t key, std::size_t& begin, std::size_t& end) const;
  [[nodiscard]] std::int64_t find_voxel(std::int64_t i, std::int64_t j, std::int64_t k) const;
  void add_dwell(std::size_t v, double amount);

  CoverageConfig cfg_;
  double tan_half_ = 0;
  double target_ = 0, over_level_ = 0;
  Vec3 origin_ = Vec3::Zero();     // voxel (0,0,0)'s lower corner
  std::int64_t cell_voxels_ = 1;   // voxels per coarse cell side
  std::int64_t cells_[3] = {1, 1, 1};
  std::size_t size_ = 0;
  std::unique_ptr<Vec3[]> centres_;
  std::unique_ptr<double[]> dwell_;
  std::unique_ptr<std::atomic<std::uint8_t>[]> status_;  // CoverageStatus per voxel, for readers on other threads
  std::atomic<std::uint64_t> status_changes_{0};          // written by the stepping thread only
  bool publish_status_ = true;
  std::unique_ptr<std::int32_t[]> ijk_;        // 3 per voxel
  std::unique_ptr<std::uint64_t[]> cell_of_;   // sorted ascending (voxels ordered by cell, then ijk)
  std::unique_ptr<std::uint64_t[]> voxel_key_; // within a cell, ascending
  mutable std::unique_ptr<std::uint32_t[]> queue_;  // report's search buffers
  mutable std::unique_ptr<std::uint8_t[]> seen_;
  std::size_t blasted_ = 0, over_ = 0;
  std::size_t max_per_step_ = 0;
  double blast_seconds_ = 0;
};

}  // namespace vf2
