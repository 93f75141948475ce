# vf2::drivers_denso — the DENSO arm link: RobotLink over any ByteStream, speaking the vf2 line protocol v1.
# The serial port itself comes from vf2::drivers_serial (wired by the board).
vf2_glob_library(NAME vf2_drivers_denso EXPORT_NAME drivers_denso PUBLIC vf2::hal vf2::config)
