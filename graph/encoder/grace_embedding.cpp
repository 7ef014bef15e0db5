#include "graph/encoder/grace_embedding.h"

#include <stdexcept>

namespace feasiflow::graph {

std::string to_string(GraceEmbedding embedding) {
  return embedding == GraceEmbedding::part_mean ? "part_mean" : "surface_messages";
}

const std::vector<std::string>& grace_embedding_names() {
  static const std::vector<std::string> names{to_string(GraceEmbedding::surface_messages), to_string(GraceEmbedding::part_mean)};
  return names;
}

GraceEmbedding grace_embedding_from_string(const std::string& name) {
  for (const GraceEmbedding e : {GraceEmbedding::part_mean, GraceEmbedding::surface_messages}) {
    if (name == to_string(e)) return e;
  }
  throw std::invalid_argument("unknown embedding \"" + name + "\" (part_mean or surface_messages)");
}

}  // namespace feasiflow::graph
