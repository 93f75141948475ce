# The Debian packages, checked the way a site would meet them.
#   cmake -DBUILD_DIR=b -DWORK=dir -DVERSION=x.y.z -DSCRIPTS=cmake/packaging -DVF2D=vf2d -P check_packages.cmake
# 1. cpack -G DEB in the build folder gives exactly vf2_<version>_<arch>.deb and vf2-dev_<version>_<arch>.deb;
# 2. dpkg-deb -I: names, version, vf2 Depends on adduser (and the libraries dpkg-shlibdeps found), vf2-dev on
#    vf2 (= version); vf2 has postinst, postrm and the limits file as a conffile;
# 3. dpkg-deb -c: the programs in /usr/bin, the unit under systemd/system/, the rules under udev/rules.d/,
#    the example configurations, the limits file; vf2-dev: headers, static libraries, the CMake package;
# 4. the maintainer scripts run with every system command they call replaced by a logging stub (PATH),
#    never touching this machine's users: a fresh install creates the system user vf2 and puts it in
#    dialout and plugdev, creates /var/lib/vf2/{store,telemetry} owned by vf2; an upgrade (the user
#    exists) does not create it again; a purge removes only empty state folders;
# 5. the vf2 package unpacked into a scratch root (dpkg -x): its vf2d says the build's --version and runs
#    the main job `vf2d --board sim --scenario ibeam-blast --quick` (exit 0, summary.json written).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
endfunction()
function(require text what)
  foreach(pattern IN LISTS ARGN)
    string(FIND "${text}" "${pattern}" at)
    if(at LESS 0)
      message(FATAL_ERROR "${what}: '${pattern}' missing in:\n${text}")
    endif()
  endforeach()
endfunction()

# 1.
run(cpack -G DEB -B "${WORK}/deb" --config "${BUILD_DIR}/CPackConfig.cmake")
run(dpkg --print-architecture)
string(STRIP "${OUT}" arch)
file(GLOB debs RELATIVE "${WORK}/deb" "${WORK}/deb/*.deb")
list(SORT debs)
set(want "vf2-dev_${VERSION}_${arch}.deb;vf2_${VERSION}_${arch}.deb")
if(NOT debs STREQUAL want)
  message(FATAL_ERROR "cpack made '${debs}', expected '${want}'")
endif()
set(vf2 "${WORK}/deb/vf2_${VERSION}_${arch}.deb")
set(dev "${WORK}/deb/vf2-dev_${VERSION}_${arch}.deb")

# 2.
run(dpkg-deb -I "${vf2}")
require("${OUT}" "vf2 control" "Package: vf2\n" "Version: ${VERSION}\n" "Architecture: ${arch}\n" "Depends: adduser, "
        "libftdi1-2" "libserialport0" "libsodium23" " postinst " " postrm " " conffiles ")
run(dpkg-deb -f "${vf2}" Depends)
message(STATUS "vf2 Depends: ${OUT}")
run(dpkg-deb -I "${dev}")
require("${OUT}" "vf2-dev control" "Package: vf2-dev\n" "Depends: vf2 (= ${VERSION})" "libeigen3-dev")
file(MAKE_DIRECTORY "${WORK}/control")
run(dpkg-deb -e "${vf2}" "${WORK}/control")
file(READ "${WORK}/control/conffiles" conffiles)
require("${conffiles}" "conffiles" "/etc/security/limits.d/vf2.conf")
foreach(s postinst postrm)
  run(sh -n "${WORK}/control/${s}")
  file(READ "${SCRIPTS}/${s}" src)
  file(READ "${WORK}/control/${s}" shipped)
  if(NOT src STREQUAL shipped)
    message(FATAL_ERROR "the package's ${s} is not cmake/packaging/${s}")
  endif()
endforeach()

# 3.
run(dpkg-deb -c "${vf2}")
require("${OUT}" "vf2 contents" "./usr/bin/vf2d\n" "./usr/bin/vf2ctl\n" "./usr/bin/vf2map\n" "./usr/bin/vf2hil\n"
        "./usr/lib/systemd/system/vf2d.service\n" "./usr/lib/udev/rules.d/60-vf2.rules\n"
        "./usr/share/vf2/config/bridge_pc.toml\n" "./usr/share/vf2/config/sim.toml\n"
        "./usr/share/vf2/plots/plot_run.py\n" "./etc/security/limits.d/vf2.conf\n")
string(FIND "${OUT}" ".a\n" static_in_runtime)
string(FIND "${OUT}" "/include/" headers_in_runtime)
if(NOT static_in_runtime EQUAL -1 OR NOT headers_in_runtime EQUAL -1)
  message(FATAL_ERROR "vf2 carries headers or static libraries (they belong in vf2-dev):\n${OUT}")
endif()
run(dpkg-deb -c "${dev}")
require("${OUT}" "vf2-dev contents" "/usr/include/vf2/core/controller.hpp\n" "/usr/include/vf2/version.hpp\n"
        "/usr/lib/libvf2core.a\n" "/usr/lib/cmake/vf2/vf2Config.cmake\n" "/usr/lib/cmake/vf2/vf2Targets.cmake\n")
string(FIND "${OUT}" "/usr/bin/" bin_in_dev)
if(NOT bin_in_dev EQUAL -1)
  message(FATAL_ERROR "vf2-dev carries programs (they belong in vf2):\n${OUT}")
endif()

# 4. The maintainer scripts against logging stubs. getent's answer is the stub's first argument file.
set(stubs "${WORK}/stubs")
file(MAKE_DIRECTORY "${stubs}")
foreach(cmd adduser addgroup install udevadm systemctl rmdir)
  file(WRITE "${stubs}/${cmd}" "#!/bin/sh\necho \"${cmd} $*\" >> \"${WORK}/calls.log\"\n")
endforeach()
file(WRITE "${stubs}/getent" "#!/bin/sh\necho \"getent $*\" >> \"${WORK}/calls.log\"\n[ \"$1\" = passwd ] && [ -e \"${WORK}/user-exists\" ] && exit 0\n[ \"$1\" = group ] && exit 0\nexit 2\n")
file(GLOB stub_files "${stubs}/*")
file(CHMOD ${stub_files} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(ENV{PATH} "${stubs}:/usr/bin:/bin")
run(sh "${WORK}/control/postinst" configure)
file(READ "${WORK}/calls.log" calls)
require("${calls}" "postinst configure (fresh)"
        "adduser --system --group --home /var/lib/vf2 --no-create-home --gecos vf2 controller daemon vf2\n"
        "adduser vf2 dialout\n" "adduser vf2 plugdev\n"
        "install -d -o vf2 -g vf2 -m 0750 /var/lib/vf2 /var/lib/vf2/store /var/lib/vf2/telemetry\n")
file(REMOVE "${WORK}/calls.log")
file(WRITE "${WORK}/user-exists" "")
run(sh "${WORK}/control/postinst" configure 0.0.9)
file(READ "${WORK}/calls.log" calls)
string(FIND "${calls}" "adduser --system" again)
if(NOT again EQUAL -1)
  message(FATAL_ERROR "postinst on an upgrade creates the user again:\n${calls}")
endif()
require("${calls}" "postinst configure (upgrade)" "adduser vf2 dialout\n" "install -d -o vf2 -g vf2")
file(REMOVE "${WORK}/calls.log")
run(sh "${WORK}/control/postinst" abort-upgrade)
if(EXISTS "${WORK}/calls.log")
  file(READ "${WORK}/calls.log" calls)
  message(FATAL_ERROR "postinst abort-upgrade did something:\n${calls}")
endif()
run(sh "${WORK}/control/postrm" remove)
if(EXISTS "${WORK}/calls.log")
  file(READ "${WORK}/calls.log" calls)
  string(FIND "${calls}" "rmdir" removed)
  if(NOT removed EQUAL -1)
    message(FATAL_ERROR "postrm remove (not purge) removes state folders:\n${calls}")
  endif()
endif()
unset(ENV{PATH})
set(ENV{PATH} "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin")

# 5. Unpacked into a scratch root: the main job from the packaged vf2d.
set(root "${WORK}/root")
run(dpkg -x "${vf2}" "${root}")
run(${VF2D} --version)
set(built "${OUT}")
run("${root}/usr/bin/vf2d" --version)
if(NOT OUT STREQUAL built)
  message(FATAL_ERROR "the packaged vf2d says '${OUT}', the build's '${built}'")
endif()
run("${root}/usr/bin/vf2d" --board sim --scenario ibeam-blast --quick --no-status --out "${WORK}/main-job")
if(NOT EXISTS "${WORK}/main-job/summary.json")
  message(FATAL_ERROR "the packaged vf2d's main job wrote no summary.json")
endif()
file(READ "${WORK}/main-job/summary.json" summary)
require("${summary}" "main job summary" "\"passed\": true")
message(STATUS "packages checked: ${debs}; the unpacked vf2d (${built}) ran the main job --quick")
