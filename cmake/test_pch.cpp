// The donor translation unit of the tests' shared precompiled header (cmake/Vf2Testing.cmake); no code.
