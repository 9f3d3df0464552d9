#pragma once
// Line-by-line reading of the text motion formats, with file:line in every error.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "usolver/core/errors.hpp"

namespace usolver::motion::detail {

class TextLines {
 public:
  explicit TextLines(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw BadInputError(path + ": cannot open the file");
  }
  /// Next line without its CR/LF; false at end of file.
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw BadInputError(path_ + ":" + std::to_string(number_) + ": " + what);
  }
  double number(const std::string& token) const {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0' || !std::isfinite(v)) fail("expected a finite number, got '" + token + "'");
    return v;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  int number_ = 0;
};

inline std::vector<std::string> split(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  for (std::string t; s >> t;) out.push_back(t);
  return out;
}

}  // namespace usolver::motion::detail
