#include "common/output_schema.h"

#include <stdexcept>

namespace feasiflow::common {

nlohmann::json with_schema(const std::string& kind, nlohmann::json doc) {
  if (!doc.is_object()) throw std::invalid_argument("with_schema: an output document is a JSON object");
  doc["schema"] = "feasiflow." + kind;
  doc["schema_version"] = kOutputSchemaVersion;
  return doc;
}

}  // namespace feasiflow::common
