#include "lsma/output/vtk_xml.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <type_traits>
#include <vector>

#include "lsma/core/error.hpp"

namespace lsma {

// The raw bytes are written as the host holds them, and the file says LittleEndian.
static_assert(std::endian::native == std::endian::little, "the VTU writer assumes little-endian");

VtkXmlFile::VtkXmlFile(VtuFormat format, std::string_view type, VtuPrecision precision)
    : format_(format), precision_(precision) {
  xml_ = "<?xml version=\"1.0\"?>\n<VTKFile type=\"";
  xml_ += type;
  xml_ += "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"";
  if (format_ == VtuFormat::binary) xml_ += " compressor=\"vtkZLibDataCompressor\"";
  xml_ += ">\n";
}

void VtkXmlFile::open_array(std::string_view type, std::string_view name, int components) {
  xml_ += "<DataArray type=\"";
  xml_ += type;
  xml_ += '"';
  if (!name.empty()) {
    xml_ += " Name=\"";
    xml_ += name;
    xml_ += '"';
  }
  if (components > 0) xml_ += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  if (format_ == VtuFormat::binary)
    xml_ += " format=\"appended\" offset=\"" + std::to_string(appended_.size()) + "\"/>\n";
  else
    xml_ += " format=\"ascii\">\n";
}

void VtkXmlFile::append_binary(const void* data, std::size_t bytes) {
  const auto* in = static_cast<const Bytef*>(data);
  const std::size_t blocks = (bytes + block_size - 1) / block_size;
  std::vector<std::uint64_t> header(3 + blocks);
  header[0] = blocks;
  header[1] = block_size;
  header[2] = bytes % block_size;  // 0: the last block is full (or there is none)
  std::string body;
  std::vector<Bytef> out(compressBound(block_size));
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t n = std::min(block_size, bytes - b * block_size);
    uLongf size = static_cast<uLongf>(out.size());
    const int rc = compress2(out.data(), &size, in + b * block_size, static_cast<uLong>(n),
                             Z_DEFAULT_COMPRESSION);
    LSMA_REQUIRE(rc == Z_OK, "zlib compress2 failed");
    header[3 + b] = size;
    body.append(reinterpret_cast<const char*>(out.data()), size);
  }
  appended_.append(reinterpret_cast<const char*>(header.data()),
                   header.size() * sizeof(std::uint64_t));
  appended_ += body;
}

namespace {

void append_text(std::string& out, double x) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g ", x);
  out.append(buf, static_cast<std::size_t>(n));
}
void append_text(std::string& out, long long x) {
  out += std::to_string(x);
  out += ' ';
}

template <class T>
void append_values(std::string& xml, const T* values, std::size_t count, int components) {
  const std::size_t per_line = components > 1 ? static_cast<std::size_t>(components) : 10;
  for (std::size_t k = 0; k < count; ++k) {
    if constexpr (std::is_floating_point_v<T>)
      append_text(xml, values[k]);
    else
      append_text(xml, static_cast<long long>(values[k]));
    if ((k + 1) % per_line == 0) xml.back() = '\n';
  }
  if (xml.back() != '\n') xml += '\n';
  xml += "</DataArray>\n";
}

}  // namespace

void VtkXmlFile::array(std::string_view name, int components, const double* values,
                       std::size_t count) {
  if (format_ == VtuFormat::ascii) {
    open_array("Float64", name, components);
    append_values(xml_, values, count, components);
  } else if (precision_ == VtuPrecision::float64) {
    open_array("Float64", name, components);
    append_binary(values, count * sizeof(double));
  } else {
    open_array("Float32", name, components);
    const std::vector<float> rounded(values, values + count);  // to nearest (IEEE default)
    append_binary(rounded.data(), count * sizeof(float));
  }
}

void VtkXmlFile::array(std::string_view name, int components, const std::int32_t* values,
                       std::size_t count) {
  open_array("Int32", name, components);
  if (format_ == VtuFormat::binary)
    append_binary(values, count * sizeof(std::int32_t));
  else
    append_values(xml_, values, count, components);
}

void VtkXmlFile::array(std::string_view name, int components, const std::uint8_t* values,
                       std::size_t count) {
  open_array("UInt8", name, components);
  if (format_ == VtuFormat::binary)
    append_binary(values, count);
  else
    append_values(xml_, values, count, components);
}

std::string VtkXmlFile::finish() {
  if (format_ == VtuFormat::binary) {
    xml_ += "<AppendedData encoding=\"raw\">\n_";
    xml_ += appended_;
    xml_ += "\n</AppendedData>\n";
  }
  xml_ += "</VTKFile>\n";
  return std::move(xml_);
}

}  // namespace lsma
