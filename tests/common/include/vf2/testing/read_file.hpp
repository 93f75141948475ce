#pragma once
// A whole text file as one string, for tests that read fixtures and shipped configurations. A file that
// cannot be opened throws, naming the path, so the test fails with the reason instead of comparing "".
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace vf2::testing {

inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in.good()) throw std::runtime_error("cannot open test input '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace vf2::testing
