// GraceEmbedding: what an assembly's embedding (the flow's input, `hidden` values) is made of.
//  - part_mean: the mean over its parts of the final part embeddings — GRACE's reference
//    (reference/grace.md, "Flow").
//  - surface_messages: the mean over its surfaces of the last surface layer's output before that
//    layer's instance norm. The per-graph norm standardises each channel over the nodes of one
//    graph, which takes from every node the graph's level and spread of the channel; the mean of
//    normalised part embeddings keeps little more than the shape of each channel over 5 or 6
//    parts. On the paper-size data set this embedding raised a 109-layer flow's test AUROC from
//    0.76 / 0.65 to 0.84 / 0.77 (5 / 6 parts; README, "The embedding").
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
