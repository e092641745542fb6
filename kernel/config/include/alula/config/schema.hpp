// JSON Schema (draft 2020-12) of one plugin type's parameter object.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "alula/abi.h"

namespace alula::config {

// {"title": type_name, "type": "object", "properties": {...}, "required": [...],
//  "additionalProperties": false}. "type" is {"const": type_name} and required; other
// reserved keys are strings (label) or unconstrained. Each parameter has its JSON type
// (REAL and INTEGER: a number or an expression string), enum, minItems/maxItems,
// minimum/maximum or exclusiveMinimum/exclusiveMaximum (finite bounds only), description
// = doc + " [unit]" and default (when the declared default parses). Required parameters
// are listed in "required". The caller assembles the whole document ($schema, $defs,
// ...).
nlohmann::json param_object_schema(const std::string& type_name,
                                   const alula_param_decl* decls, alula_index n,
                                   const std::vector<std::string>& reserved);

}  // namespace alula::config
