// Limits: the largest size that a file or an option may make each costly thing, so that a hostile
// or mistaken input (a mesh in metres read as millimetres, a header claiming 10^9 faces, a count of
// 2·10^9 designs) is refused at once with exit 2 instead of running for hours or until memory is
// gone. Each is raised for one run with the CLI's global option `--limit NAME=N`; docs/hardening.md
// lists them with their defaults.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace feasiflow::common {

struct Limits {
  std::int64_t mesh_file_mb = 512;         // bytes of one mesh file, MiB (read whole before parsing)
  std::int64_t mesh_triangles = 2000000;   // triangles of one mesh (the header's count, then the mesh's)
  std::int64_t part_surfaces = 20000;      // surfaces (planar faces and curved patches) segmented on one mesh
  std::int64_t design_parts = 1000;        // parts of one assembly.json
  std::int64_t design_surfaces = 100000;   // surfaces of one design (their point samples and distances grow with it)
  std::int64_t designs = 10000000;         // designs that one generate or experiment run may be asked for
  std::int64_t flow_blocks = 10000;        // coupling blocks of a flow (a config or --layers)
};

// The limits of this process: the defaults unless set_limit changed them.
const Limits& limits();

// Sets one limit from "NAME=N" (N a positive integer). Throws InputError("--limit", NAME, …) for an
// unknown name or a bad number.
void set_limit(const std::string& assignment);

// The names of the limits, in Limits' order.
std::vector<std::string> limit_names();

// Throws InputError(file, field, "<what> N is over the limit of M …(how to raise it)") when value
// exceeds the limit named name. what says what was counted ("the header's face count").
void check_limit(const std::string& name, std::int64_t value, const std::string& file, const std::string& field, const std::string& what);

}  // namespace feasiflow::common
