# vf2::viewer — the operator station's host I/O (like rtos_port, but above the boards: it reads the
# runtime's ViewSnapshot): the channels (JSON, foxglove.* schemas), the MCAP writer and recorder, and the
# viewer server (HTTP page + Foxglove WebSocket protocol v1). Used by vf2d and vf2hil; never real time.
find_package(ZLIB REQUIRED)  # CRC-32 of the MCAP records (zlib1g-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZSTD REQUIRED libzstd)  # zstd-compressed MCAP chunks (libzstd-dev)
# A library (tools/ installs as "runtime" by default): its archive and headers belong to vf2-dev; the page to vf2.
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME dev)
vf2_glob_library(NAME vf2_viewer EXPORT_NAME viewer PUBLIC vf2::runtime PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB
                  ${LIBZSTD_LINK_LIBRARIES})
# Linked by full path (not PkgConfig::), as drivers/serial does, so the installed export needs no pkg-config step.
target_include_directories(vf2_viewer PRIVATE ${LIBZSTD_INCLUDE_DIRS})
target_compile_definitions(vf2_viewer PRIVATE VF2_VIEWER_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web"
                                              VF2_VIEWER_INSTALLED_WEB_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vf2/web")
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vf2/web COMPONENT runtime)
