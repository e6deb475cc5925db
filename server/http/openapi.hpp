#pragma once
// The OpenAPI 3 document of GET /api/openapi.json: paths generated from the route table
// (route_table.hpp), schemas from openapi_schemas.cpp.
#include <nlohmann/json.hpp>

namespace quadlab::server {

const nlohmann::json& openapi_document();

// components.schemas: Spec, SpecPatch, Result, Error, SessionView, ...
nlohmann::json openapi_schemas();

}  // namespace quadlab::server
