target_sources(lsma_lib PRIVATE
  toml_reader.cpp
  key_table.cpp
  deck.cpp
  atomic_file.cpp
  utf8.cpp
)
