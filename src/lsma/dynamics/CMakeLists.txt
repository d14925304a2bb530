target_sources(lsma_lib PRIVATE
  stable_time_step.cpp
  explicit_dynamics.cpp
  ledger_check.cpp
  ledger_sums.cpp
  dynamic_relaxation.cpp
)
