target_sources(lsma_lib PRIVATE
  mesh_check.cpp
  gmsh_reader.cpp
  structured_mesh.cpp
  node_sets.cpp
  boundary_edges.cpp
)
