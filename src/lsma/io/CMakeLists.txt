target_sources(lsma_lib PRIVATE
  toml_reader.cpp
  deck.cpp
  atomic_file.cpp
  vtu_writer.cpp
)
