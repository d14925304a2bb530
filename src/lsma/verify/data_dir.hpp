// Where the studies find their data at run time (the compact tension meshes under
// examples/, the figure scripts under scripts/): nothing about the source tree is compiled
// in, so a binary works from any working directory and after `cmake --install`.
#pragma once

#include <string>

namespace lsma {

/// The first folder holding examples/ and scripts/ among:
///   1. $LSMA_DATA_DIR, if set (an error if it does not hold them);
///   2. <folder of the running binary>/share/lsma  (the build tree: CMake copies them there);
///   3. <folder of the running binary>/../share/lsma  (an installed tree: bin/ and share/).
///   4. when the library is inside a shared object that is not the running binary (the
///      Python module, run by python3): <its folder>/../share/lsma (build/python/) and
///      <its folder>/../../../share/lsma (<prefix>/lib/python3/dist-packages/).
/// Throws InputError naming the places tried when none holds them.
std::string data_dir();

}  // namespace lsma
