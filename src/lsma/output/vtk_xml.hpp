// The data arrays of a VTK XML file (the VTK file formats' XML "DataArray"), in one of two
// encodings ([output] vtu_format, docs/deck.md):
//  - ascii: the values inline, as text (Float64 with 9 significant digits, "%.9g");
//  - binary: every array raw (little-endian) in one <AppendedData
//    encoding="raw"> section after the XML, each DataArray pointing at its bytes by
//    offset="..." (counted from the byte after the section's '_'), compressed with zlib as
//    VTK's vtkZLibDataCompressor reads it: the file says header_type="UInt64" and
//    compressor="vtkZLibDataCompressor", and each array's bytes are cut into blocks of
//    block_size bytes (the last one possibly shorter), each compressed on its own, behind a
//    header of UInt64 [number of blocks, block_size, size of the last block if it is partial
//    (0 when it is full), compressed size of each block]. The floating-point arrays are
//    Float32 (each double rounded to the nearest float: relative error <= 2^-24, values
//    beyond FLT_MAX become inf) or Float64 (exact), [output] vtu_precision; the integer
//    arrays keep their types.
// The caller writes the XML around the arrays; finish() closes the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "lsma/core/vocabulary.hpp"

namespace lsma {

class VtkXmlFile {
 public:
  static constexpr std::size_t block_size = 32768;  // uncompressed bytes per block (VTK's)

  /// Starts the XML: the declaration and <VTKFile type="..."> with its encoding's attributes.
  /// precision: the binary arrays' floating-point type (ASCII is always Float64 text).
  VtkXmlFile(VtuFormat format, std::string_view type,
             VtuPrecision precision = VtuPrecision::float32);

  /// The XML so far, to which the caller appends its elements between the arrays.
  std::string& xml() { return xml_; }

  /// A DataArray of count values, NumberOfComponents = components (0: the attribute left out).
  /// name may be empty (Points).
  void array(std::string_view name, int components, const double* values, std::size_t count);
  void array(std::string_view name, int components, const std::int32_t* values, std::size_t count);
  void array(std::string_view name, int components, const std::uint8_t* values, std::size_t count);

  /// Closes the file (the appended data, </VTKFile>) and returns it.
  std::string finish();

 private:
  void open_array(std::string_view type, std::string_view name, int components);
  void append_binary(const void* data, std::size_t bytes);
  VtuFormat format_;
  VtuPrecision precision_;
  std::string xml_;
  std::string appended_;  // binary: the compressed arrays, in order
};

}  // namespace lsma
