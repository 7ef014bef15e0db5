// GraceEmbedding: what an assembly's embedding (the flow's input, `hidden` values) is made of.
//  - part_mean: the mean over its parts of the final part embeddings — GRACE's reference
//    (docs/reference/grace-original.md, "Flow").
//  - surface_messages: the mean over its surfaces of the last surface layer's output before that
//    layer's instance norm. The per-graph norm standardises each channel over the nodes of one
//    graph, which takes from every node the graph's level and spread of the channel; the mean of
//    normalised part embeddings keeps little more than the shape of each channel over 5 or 6
//    parts. On the paper-size data set this embedding raised the flows' test AUROC well above
//    part_mean's (docs/results/grace.md, "The embedding").
//  - surface_messages_spread: surface_messages followed by the standard deviation over the
//    surfaces of the same values (2 · hidden values). A mean hides one surface out of line with
//    the rest — a part moved off its place changes few surfaces' messages.
//  - surface_messages_extremes: surface_messages_spread followed by the maximum and the minimum
//    over the surfaces of the same values (4 · hidden values): each channel's most extreme
//    surface, which a standard deviation over 30–60 surfaces dilutes.
#pragma once

#include <string>
#include <vector>

namespace feasiflow::graph {

enum class GraceEmbedding { part_mean, surface_messages, surface_messages_spread, surface_messages_extremes };

// "part_mean", "surface_messages", "surface_messages_spread", "surface_messages_extremes"
std::string to_string(GraceEmbedding embedding);
// Every name to_string gives, for command-line checks: "surface_messages", "part_mean",
// "surface_messages_spread", "surface_messages_extremes".
const std::vector<std::string>& grace_embedding_names();
// Throws std::invalid_argument naming the accepted values for any other name.
GraceEmbedding grace_embedding_from_string(const std::string& name);

}  // namespace feasiflow::graph
