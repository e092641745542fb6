// The JSON Schema of a config: the kernel's sections and every registered type.
#pragma once

#include <nlohmann/json.hpp>

#include "alula/kernel/registry.hpp"

namespace alula::kernel {

nlohmann::json config_schema(const Registry& registry);

}  // namespace alula::kernel
