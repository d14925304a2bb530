target_sources(lsma_lib PRIVATE problem.cpp probes.cpp static_run.cpp dynamic_run.cpp crack_report.cpp
  vtu_frame.cpp run_control.cpp thread_tuner.cpp run_guard.cpp checkpoint.cpp interrupt.cpp
  output_dir.cpp streamed_file.cpp)
