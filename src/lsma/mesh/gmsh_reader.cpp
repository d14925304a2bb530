// TEMPORARY STUB
#include "lsma/mesh/gmsh_reader.hpp"
#include "lsma/core/error.hpp"
namespace lsma { TriMesh read_gmsh(const std::string& path) { throw InputError(path + ": gmsh reader not built yet"); } }
