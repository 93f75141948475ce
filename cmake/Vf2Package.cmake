# Debian packages by CPack (`cpack -G DEB` in a build folder, or `cmake --build B --target package`):
#   vf2_<version>_<arch>.deb      (component runtime) the programs in /usr/bin, the systemd unit
#                                 (/usr/lib/systemd/system/vf2d.service), the udev rules for the Falcon and the
#                                 USB-serial adapters (/usr/lib/udev/rules.d/60-vf2.rules), the example
#                                 configurations and the plot script (/usr/share/vf2), the real-time limits
#                                 (/etc/security/limits.d/vf2.conf), and maintainer scripts that create the
#                                 system user vf2 (in dialout and plugdev) and /var/lib/vf2/{store,telemetry};
#   vf2-dev_<version>_<arch>.deb  (component dev) the headers, the static libraries and the CMake package
#                                 (find_package(vf2)), depending on vf2 of the same version.
# The programs find their data under CMAKE_INSTALL_PREFIX: a package for a site is built from a folder
# configured with -DCMAKE_INSTALL_PREFIX=/usr (the `package` preset); the presets' own prefix
# (build/<preset>/install) is for `cmake --install` tests. tests/packaging checks the packages.

# The limits file goes to /etc: only in a component install (what CPack does), never by a plain
# `cmake --install --prefix DIR`, which must not write outside DIR.
install(FILES "${CMAKE_CURRENT_LIST_DIR}/packaging/vf2-limits.conf" DESTINATION /etc/security/limits.d
        RENAME vf2.conf COMPONENT runtime EXCLUDE_FROM_ALL)

if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  # Not an error (the tests make packages from any build folder), but such packages' vf2hil and vf2ctl
  # look for the plots and example configurations under this prefix, not /usr/share/vf2.
  message(STATUS "vf2 packages: CMAKE_INSTALL_PREFIX is ${CMAKE_INSTALL_PREFIX}, not /usr: for a site's packages "
                 "use the `package` preset (cmake --preset package && cmake --build --preset package && cd build/package && cpack)")
endif()

set(CPACK_PACKAGE_NAME vf2)
set(CPACK_PACKAGE_VENDOR "vf2 project")
set(CPACK_PACKAGE_CONTACT "vf2 maintainers <vf2@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <name>_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the libraries' packages from the binaries (dpkg-shlibdeps)
# Stripped: the RelWithDebInfo binaries are ~90 MB of debug information (keep the build folder, or its
# unstripped binaries, for a post-mortem of a site's core dump). gzip: xz took minutes on the 2-core VM.
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME vf2)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "vf2 haptic teleoperation controller: daemon, tools, unit, udev rules. vf2d (the controller daemon: --board sim anywhere, --board bridge_pc on site), vf2ctl, vf2map, vf2hil, vf2bench; the systemd unit (not enabled on install), udev rules for the Novint Falcon and the USB-serial adapters, example configurations, real-time limits for the vf2 group.")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3-matplotlib")  # vf2hil's plots
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    "${CMAKE_CURRENT_LIST_DIR}/packaging/postinst;${CMAKE_CURRENT_LIST_DIR}/packaging/postrm;${CMAKE_CURRENT_LIST_DIR}/packaging/conffiles")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)

set(CPACK_DEBIAN_DEV_PACKAGE_NAME vf2-dev)
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "vf2 controller: headers, static libraries and CMake package. find_package(vf2) gives vf2::core and the other layers to an integrator.")
set(CPACK_COMPONENT_DEV_DEPENDS runtime)  # vf2-dev depends on vf2 of the same version
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "libeigen3-dev (>= 3.4), libtomlplusplus-dev, libsodium-dev, libftdi1-dev, libserialport-dev, libzstd-dev, pkg-config")
set(CPACK_DEBIAN_DEV_PACKAGE_SHLIBDEPS OFF)  # static libraries only
include(CPack)
