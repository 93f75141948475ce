# vf2::rtos — POSIX real-time services: real-time threads, monotonic clock, periodic executor with
# deadline accounting (real-time and lockstep runners), lock-free SPSC ring / triple buffer / seqlock,
# the real-time-safe log ring and the telemetry recorder. See README.md.
find_package(Threads REQUIRED)
vf2_glob_library(NAME vf2_rtos EXPORT_NAME rtos PUBLIC vf2::hal Threads::Threads)
