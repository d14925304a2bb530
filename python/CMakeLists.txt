# The Python package `lsma` (docs/python.md): pybind11 over the library, built to
# build/python/lsma/ (the extension _lsma*.so and lsma/__init__.py, which sets OpenMP's wait
# policy before the extension loads the runtime) so that
# `PYTHONPATH=build/python python3 -c "import lsma"` works.
# A shared module links the static library, whose objects must then be position independent;
# -fno-semantic-interposition keeps the calls inside the library as direct (and inlinable) as
# the executable's position-independent code has them.
set_target_properties(lsma_lib lsma_studies PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(lsma_lib PRIVATE -fno-semantic-interposition)
target_compile_options(lsma_studies PRIVATE -fno-semantic-interposition)

pybind11_add_module(lsma_python MODULE lsma_module.cpp deck_binding.cpp simulation_binding.cpp
                    json_object.cpp verify_binding.cpp crack_binding.cpp)
target_link_libraries(lsma_python PRIVATE lsma_studies)
set_target_properties(lsma_python PROPERTIES OUTPUT_NAME _lsma
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/lsma)
configure_file(lsma/__init__.py ${CMAKE_BINARY_DIR}/python/lsma/__init__.py COPYONLY)

# Installed beside the CLI to <prefix>/lib/python3/dist-packages: on Debian's sys.path for
# prefix /usr; any other prefix needs PYTHONPATH=<prefix>/lib/python3/dist-packages.
set(LSMA_PYTHON_INSTALL_DIR "lib/python3/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python module (relative to the prefix)")
install(TARGETS lsma_python LIBRARY DESTINATION ${LSMA_PYTHON_INSTALL_DIR}/lsma)
install(FILES lsma/__init__.py DESTINATION ${LSMA_PYTHON_INSTALL_DIR}/lsma)
