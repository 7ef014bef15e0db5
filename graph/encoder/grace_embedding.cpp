#include "graph/encoder/grace_embedding.h"

#include <stdexcept>

namespace feasiflow::graph {

namespace {

constexpr GraceEmbedding kAll[] = {GraceEmbedding::surface_messages, GraceEmbedding::part_mean, GraceEmbedding::surface_messages_spread,
                                   GraceEmbedding::surface_messages_extremes};

}  // namespace

std::string to_string(GraceEmbedding embedding) {
  switch (embedding) {
    case GraceEmbedding::part_mean: return "part_mean";
    case GraceEmbedding::surface_messages: return "surface_messages";
    case GraceEmbedding::surface_messages_spread: return "surface_messages_spread";
    case GraceEmbedding::surface_messages_extremes: return "surface_messages_extremes";
  }
  throw std::logic_error("to_string: not a GraceEmbedding");
}

const std::vector<std::string>& grace_embedding_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const GraceEmbedding e : kAll) out.push_back(to_string(e));
    return out;
  }();
  return names;
}

GraceEmbedding grace_embedding_from_string(const std::string& name) {
  for (const GraceEmbedding e : kAll) {
    if (name == to_string(e)) return e;
  }
  std::string known;
  for (const std::string& n : grace_embedding_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown embedding \"" + name + "\" (one of: " + known + ")");
}

}  // namespace feasiflow::graph
