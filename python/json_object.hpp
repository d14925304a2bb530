// nlohmann::json (the summaries, the resolved deck) as Python objects: objects as dicts,
// arrays as lists, numbers as int or float (the same double, bit for bit), null as None.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace lsma::python {

pybind11::object to_python(const nlohmann::json& j);

}  // namespace lsma::python
