// printf-style formatting of one number, for the studies' markdown tables.
#pragma once

#include <cstdio>
#include <string>

namespace lsma {

inline std::string fmt(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

}  // namespace lsma
