// The donor of the tests' shared precompiled header (cmake/Vf2Testing.cmake): compiled like a test
// executable so the header can be reused by every one of them; main() comes from vf2_catch_main.
