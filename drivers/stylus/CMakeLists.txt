# vf2::drivers_stylus — a 6-DOF stylus (position + orientation, 3-DOF force) over a byte stream
# (hal/stylus_protocol.hpp, hal/mocks/STYLUS_PROTOCOL.md), behind hal::HapticDevice. See README.md.
vf2_glob_library(NAME vf2_drivers_stylus EXPORT_NAME drivers_stylus PUBLIC vf2::hal)
