#pragma once
// The board the experiments run on (boards/sim), named in vf2::hil so the experiments need no qualifier.
#include "vf2/boards/sim_board.hpp"

namespace vf2::hil {

using boards::default_sim_params;
using boards::sim_firmware_dir;
using boards::SimBoard;
using boards::SimBoardParams;

}  // namespace vf2::hil
