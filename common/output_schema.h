// output_schema: the name and version that every machine-readable output of the CLI carries
// ("schema": "feasiflow.score", "schema_version": 1), so that a reader can tell what a file or a
// --json print is and refuse one it does not know. The schemas: docs/formats.md.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace feasiflow::common {

// The version of every output schema; raised when a key changes meaning or goes.
constexpr int kOutputSchemaVersion = 1;

// Input: kind ("score", "plan", "report_summary", …) and doc, a JSON object. Output: doc with
// "schema": "feasiflow.<kind>" and "schema_version" added.
nlohmann::json with_schema(const std::string& kind, nlohmann::json doc);

}  // namespace feasiflow::common
