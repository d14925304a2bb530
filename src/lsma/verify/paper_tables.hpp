// The paper's published numbers (Tables 1 and 2, §6.2, §6.4), from data/paper_tables.json,
// compiled into the program so that reports need no file at run time.
#pragma once

#include <nlohmann/json.hpp>

namespace lsma {

const nlohmann::json& paper_tables();

}  // namespace lsma
