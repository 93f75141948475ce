# vf2::boards_bridge_pc — the site board: the real backends named by the configuration (Falcon over
# libftdi1, the DENSO port over libserialport/termios, the CAN interface over SocketCAN), the control
# task on a real-time thread; plus the systemd unit and udev rules installed with the daemon.
vf2_glob_library(NAME vf2_boards_bridge_pc EXPORT_NAME boards_bridge_pc
  PUBLIC vf2::runtime vf2::drivers_falcon vf2::drivers_denso vf2::drivers_serial vf2::drivers_estop_can
         vf2::board_common
  PRIVATE vf2::version)
install(FILES systemd/vf2d.service DESTINATION lib/systemd/system COMPONENT runtime)
install(FILES udev/60-vf2.rules DESTINATION lib/udev/rules.d COMPONENT runtime)
