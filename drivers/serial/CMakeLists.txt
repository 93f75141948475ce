# vf2::drivers_serial — ByteStream backends for serial links and the serial-port lister:
#  * libserialport for real UARTs and USB-serial adapters (8N1, baud, no flow control, timeouts);
#  * termios for pseudo-terminals and socat-bridged links (libserialport 0.1.1 cannot open a pty:
#    it asks for modem-control lines a pty does not have).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIALPORT REQUIRED libserialport)
# Linked by full path (not the PkgConfig:: imported target) so the installed export needs no
# pkg-config step in vf2Config.cmake.
vf2_glob_library(NAME vf2_drivers_serial EXPORT_NAME drivers_serial PUBLIC vf2::hal vf2::config
                 PRIVATE ${LIBSERIALPORT_LINK_LIBRARIES})
target_include_directories(vf2_drivers_serial PRIVATE ${LIBSERIALPORT_INCLUDE_DIRS})
