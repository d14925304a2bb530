target_sources(lsma_lib PRIVATE
  spring_forces.cpp
  node_frame_forces.cpp
  element_corotated_forces.cpp
  stable_time_step.cpp
  explicit_dynamics.cpp
  dynamic_relaxation.cpp
)
