# Warnings for the project's own code, as errors. Third-party headers are included as SYSTEM
# (Eigen, toml++, Catch2 come in through imported targets), so their warnings never stop the build.
#   -Wconversion/-Wsign-conversion: silent narrowing between double/float/int is how SI-unit and
#     encoder-count bugs hide; -Wshadow: shadowed state in a control loop is a classic bug source;
#   -Wnon-virtual-dtor, -Woverloaded-virtual: the HAL is built on interfaces.
# Not used: -Wnull-dereference (GCC 12 reports false positives that depend on inlining at -O2).
# -Werror only where we control the compiler (VF2_WERROR, ON by default: developer and CI presets). The `release`
# preset (the build a site runs) sets it OFF, so a newer compiler's new warning can never stop a site build; the
# warnings are still printed. Consumers of the installed package never get any of these flags (BUILD_INTERFACE).
option(VF2_WERROR "Treat warnings in the project's own code as errors" ON)
add_library(vf2_warnings INTERFACE)
add_library(vf2::warnings ALIAS vf2_warnings)
target_compile_options(vf2_warnings INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
    -Wnon-virtual-dtor -Woverloaded-virtual -Wdouble-promotion $<$<BOOL:${VF2_WERROR}>:-Werror>>)
install(TARGETS vf2_warnings EXPORT vf2Targets)
