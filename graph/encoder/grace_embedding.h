// GraceEmbedding: what an assembly's embedding (the flow's input, `hidden` values) is made of.
//  - part_mean: the mean over its parts of the final part embeddings — GRACE's reference
//    (docs/reference/grace-original.md, "Flow").
//  - surface_messages: the mean over its surfaces of the last surface layer's output before that
//    layer's instance norm. The per-graph norm standardises each channel over the nodes of one
//    graph, which takes from every node the graph's level and spread of the channel; the mean of
//    normalised part embeddings keeps little more than the shape of each channel over 5 or 6
//    parts. On the paper-size data set this embedding raised the flows' test AUROC well above
//    part_mean's (docs/results/grace.md, "The embedding").
#pragma once

#include <string>
#include <vector>

namespace feasiflow::graph {

enum class GraceEmbedding { part_mean, surface_messages };

std::string to_string(GraceEmbedding embedding);  // "part_mean", "surface_messages"
// Every name to_string gives, for command-line checks: "surface_messages", "part_mean".
const std::vector<std::string>& grace_embedding_names();
// Throws std::invalid_argument naming the accepted values for any other name.
GraceEmbedding grace_embedding_from_string(const std::string& name);

}  // namespace feasiflow::graph
