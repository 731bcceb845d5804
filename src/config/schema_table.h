// Internal to src/config: the rows of the scenario schema table (schema_table.cpp), built
// once by schema::fields().
#pragma once

#include <vector>

#include "config/schema.h"

namespace uamc::schema::detail {

std::vector<Field> build_table();

}  // namespace uamc::schema::detail
