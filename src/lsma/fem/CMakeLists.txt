target_sources(lsma_lib PRIVATE
  material.cpp
  elements.cpp
  element_model.cpp
  fe_assembly.cpp
)
