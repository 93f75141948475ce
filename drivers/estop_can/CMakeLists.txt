# vf2::drivers_estop_can — the CANopen safety-I/O link: SocketCAN and socketpair CAN channels and
# SafetyIoNode (the controller's side: NMT master, heartbeat consumer/producer, PDOs, EMCY).
vf2_glob_library(NAME vf2_drivers_estop_can EXPORT_NAME drivers_estop_can PUBLIC vf2::hal vf2::config)
