target_sources(lsma_lib PRIVATE
  break_log.cpp
  break_pass.cpp
  contact.cpp
  crack_analytics.cpp
  fracture.cpp
  strength.cpp
  softening.cpp
)
