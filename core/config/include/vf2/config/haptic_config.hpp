#pragma once
// [haptic], [workspace], [hfsc] and [operator_model]: the haptic interface of chapters 4 and 5.
// Thesis units at the edge (labelled _mm, _deg, _kgf, _mm_s), SI in the core parameter structs.
// Every key has a default (the thesis's values where it gives them), so an absent section is valid.
#include <string>

#include "vf2/config/reader.hpp"
#include "vf2/core/haptic/force_generation.hpp"
#include "vf2/core/haptic/force_limits.hpp"
#include "vf2/core/haptic/hfsc.hpp"
#include "vf2/core/haptic/operator_model.hpp"
#include "vf2/core/haptic/workspace.hpp"

namespace vf2::config {

struct HapticConfig {
  haptic::DeviceKind device = haptic::DeviceKind::ThreeDof;
  haptic::ThreeDofParams three_dof{};
  haptic::SixDofParams six_dof{};
  haptic::ForceLimitParams limits{};
  double period_s = 1e-3;                 // haptic loop period T
  double device_damping_Ns_per_m = 1.0;   // b of the passivity bound
  // The grip buttons' roles (numbers from 1, the device's bit i−1): distinct, within the device's buttons
  // (the Falcon's 4, the stylus's 8). boards/README.md "Teleop's interaction modes".
  int deadman_button = 1;      // the dead-man: held = enable
  int orientation_button = 2;  // held: orientation mode (4.8)–(4.10)
  int stream_button = 3;       // held: the stream length (J7) by the cursor
};

struct WorkspaceConfig {
  haptic::WorkspaceParams params{};
};

struct HfscConfig {
  haptic::HfscParams params{};
};

struct OperatorModelConfig {
  haptic::OperatorModelParams params{};
};

// The attractive force of (4.7) is (3.28) with the [vf2] gains (`attractive`: k_att1_n, k_s_per_m,
// epsilon0; load_config passes the ones it read, the one-argument form their defaults). The retired
// [haptic] keys k_att_N, k_s_per_m and eps0 are refused with their replacement named.
[[nodiscard]] HapticConfig read_haptic(Section& s, const field::AttractiveParams& attractive);
[[nodiscard]] HapticConfig read_haptic(Section& s);
[[nodiscard]] WorkspaceConfig read_workspace(Section& s);
[[nodiscard]] HfscConfig read_hfsc(Section& s);
[[nodiscard]] OperatorModelConfig read_operator_model(Section& s);

// Cross-section check: the stiffness the hand feels at the largest scale, k_vir·k_sc_max, against the
// passivity bound b > K·T/2. Adds a warning (key haptic.k_vir_N_per_m) when it is exceeded and
// returns the check. Call after reading [haptic] and [workspace].
haptic::PassivityCheck check_haptic_passivity(const HapticConfig& h, const WorkspaceConfig& w, Diagnostics& d,
                                              const std::string& file);

}  // namespace vf2::config
