# vf2::mocks — host-side simulated devices that speak the real wire protocols.
vf2_glob_library(NAME vf2_mocks EXPORT_NAME mocks PUBLIC vf2::hal)
