// Drawing a study's figure with a python3 + matplotlib script of scripts/ (Debian's
// /usr/bin/python3), after the study's files are written.
#pragma once

#include <string>

namespace lsma {

/// Runs `/usr/bin/python3 <source>/scripts/<script> <dir>`. Returns "" on success, or one
/// line saying that `png` was not made and why.
std::string run_plot_script(const std::string& script, const std::string& dir,
                            const std::string& png);

}  // namespace lsma
