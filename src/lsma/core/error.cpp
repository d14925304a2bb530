#include "lsma/core/error.hpp"

#include <sstream>

namespace lsma {

std::string SourcePos::str() const {
  std::ostringstream s;
  s << (file.empty() ? "<input>" : file);
  if (line > 0) {
    s << ':' << line;
    if (column > 0) s << ':' << column;
  }
  return s.str();
}

InputError::InputError(const SourcePos& pos, const std::string& what)
    : std::runtime_error(pos.str() + ": " + what) {}

}  // namespace lsma
