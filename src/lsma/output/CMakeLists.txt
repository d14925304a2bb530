target_sources(lsma_lib PRIVATE vtk_xml.cpp triangle_fields.cpp vtu_writer.cpp)
