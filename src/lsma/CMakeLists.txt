# Each concern lists its own sources.
foreach(dir core fem mesh lattice forces mapping bc statics dynamics fracture io output run verify)
  add_subdirectory(${dir})
endforeach()
