#pragma once
// What the scenario tests ask of a ScenarioSummary: quick options writing into this process's scratch folder
// (vf2/testing/scratch_path.hpp: no two CTest processes share a file), a scenario's own figure by key, and
// whether a failure names a criterion.
#include <catch2/catch.hpp>

#include <string>

#include "vf2/hil/scenario.hpp"
#include "vf2/testing/scratch_path.hpp"

namespace vf2::hil::testing {

inline ScenarioOptions quick_options(const std::string& name) {
  ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = vf2::testing::scratch_path(name);
  return opt;
}

inline double figure(const ScenarioSummary& s, const std::string& key) {
  for (const auto& [k, v] : s.figures)
    if (k == key) return v;
  FAIL("no figure " << key);
  return 0.0;
}

// A failure containing `part` anywhere.
inline bool has_failure_containing(const ScenarioSummary& s, const std::string& part) {
  for (const auto& f : s.failures)
    if (f.find(part) != std::string::npos) return true;
  return false;
}

// A failure that starts with `start`.
inline bool has_failure_starting(const ScenarioSummary& s, const std::string& start) {
  for (const auto& f : s.failures)
    if (f.rfind(start, 0) == 0) return true;
  return false;
}

}  // namespace vf2::hil::testing
