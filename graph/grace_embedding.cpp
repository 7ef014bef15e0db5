#include "graph/grace_embedding.h"

#include <stdexcept>

namespace feasiflow::graph {

std::string to_string(GraceEmbedding embedding) {
  return embedding == GraceEmbedding::part_mean ? "part_mean" : "surface_messages";
}

const std::vector<std::string>& grace_embedding_names() {
  static const std::vector<std::string> names{"surface_messages", "part_mean"};
  return names;
}

GraceEmbedding grace_embedding_from_string(const std::string& name) {
  if (name == "part_mean") return GraceEmbedding::part_mean;
  if (name == "surface_messages") return GraceEmbedding::surface_messages;
  throw std::invalid_argument("unknown embedding \"" + name + "\" (part_mean or surface_messages)");
}

}  // namespace feasiflow::graph
