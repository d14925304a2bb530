# One file pair per force law of the spring network (docs/architecture.md).
target_sources(lsma_lib PRIVATE
  reference_forces.cpp
  linear_kernel.cpp
  node_frame_forces.cpp
  node_frame_sweep.cpp
  element_corotated_forces.cpp
  stiffness_entries.cpp
)
