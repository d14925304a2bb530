# Each concern lists its own sources.
foreach(dir core fem mesh lattice mapping bc statics dynamics io run verify)
  add_subdirectory(${dir})
endforeach()
