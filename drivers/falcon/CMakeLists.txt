# vf2::drivers_falcon — the Novint Falcon over USB: libftdi1 backend of hal::FtdiLink, the
# firmware loader, homing/LEDs and FalconDevice (hal::HapticDevice). See README.md.
# pkg-config rather than LibFTDI1Config.cmake: it also yields libusb-1.0's include directory,
# which the raw FTDI divisor request (libusb_control_transfer) needs.
find_package(PkgConfig REQUIRED)
pkg_check_modules(VF2_LIBFTDI1 REQUIRED IMPORTED_TARGET libftdi1)
vf2_glob_library(NAME vf2_drivers_falcon EXPORT_NAME drivers_falcon
                 PUBLIC vf2::hal vf2::config
                 PRIVATE PkgConfig::VF2_LIBFTDI1)
