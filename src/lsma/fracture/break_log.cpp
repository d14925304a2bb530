#include "lsma/fracture/break_log.hpp"

#include <cstdio>

namespace lsma {

std::string break_log_csv(const std::vector<BreakEvent>& events) {
  std::string out = "time,step,spring,x,y,strain,threshold,mode\n";
  char buf[256];
  for (const auto& e : events) {
    std::snprintf(buf, sizeof buf, "%.9g,%ld,%d,%.9g,%.9g,%.9g,%.9g,%s\n", e.time, e.step, e.spring,
                  e.x, e.y, e.strain, e.threshold, to_string(e.mode));
    out += buf;
  }
  return out;
}

}  // namespace lsma
