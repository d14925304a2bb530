#include "lsma/core/error.hpp"

namespace lsma {

std::string SourcePos::str() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s;
}

InputError::InputError(const SourcePos& pos, const std::string& what)
    : std::runtime_error(pos.str() + ": " + what) {}

}  // namespace lsma
