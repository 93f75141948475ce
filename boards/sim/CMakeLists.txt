# vf2::boards_sim — the simulation board: the real drivers wired to the mocks through in-memory
# transports (FtdiWire, MemoryBytePipe, MemoryCanBus), lockstep clock. The experiments that run on it
# (scenarios, campaigns) are one layer up, in hil/.
vf2_glob_library(NAME vf2_boards_sim EXPORT_NAME boards_sim
  PUBLIC vf2::runtime vf2::mocks vf2::drivers_falcon vf2::drivers_stylus vf2::drivers_denso vf2::drivers_estop_can vf2::board_common)
