#include "samples/generator/catalog_generator.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "common/input_error.h"
#include "geometry/load_mesh.h"

namespace feasiflow::samples {

namespace {

constexpr double kSolidSide = 0.5;     // a side is a mating face when the mesh covers this much of it
constexpr double kOnPlaneMm = 0.01;    // a face lies on a box side within this distance
constexpr double kMinOverlapMm = 1.0;  // a mate's faces overlap at least this much each way
constexpr int kAttemptsPerPart = 400;  // proposals before the structure is started again
constexpr int kRestarts = 50;          // fresh starts before the catalog is declared unusable

int axis_of(int side) { return side / 2; }
bool positive(int side) { return side % 2 == 1; }
int opposite(int side) { return side ^ 1; }

// Fraction of each box side covered by mesh faces lying on it, facing out of it.
std::array<double, 6> side_coverage(const geometry::TriangleMesh& mesh, const Eigen::AlignedBox3d& box) {
  std::array<double, 6> area{};
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    const Eigen::Vector3d a = mesh.vertices_mm.row(mesh.faces(f, 0)), b = mesh.vertices_mm.row(mesh.faces(f, 1)),
                          c = mesh.vertices_mm.row(mesh.faces(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double twice_area = n.norm();
    if (twice_area <= 0.0) continue;
    for (int side = 0; side < 6; ++side) {
      const int k = axis_of(side);
      const double plane = positive(side) ? box.max()[k] : box.min()[k];
      const double outward = positive(side) ? 1.0 : -1.0;
      if (n[k] * outward < 0.99 * twice_area) continue;
      if (std::abs(a[k] - plane) > kOnPlaneMm || std::abs(b[k] - plane) > kOnPlaneMm || std::abs(c[k] - plane) > kOnPlaneMm) continue;
      area[static_cast<std::size_t>(side)] += 0.5 * twice_area;
    }
  }
  const Eigen::Vector3d size = box.sizes();
  std::array<double, 6> coverage{};
  for (int side = 0; side < 6; ++side) {
    const int k = axis_of(side);
    const double full = size[(k + 1) % 3] * size[(k + 2) % 3];
    coverage[static_cast<std::size_t>(side)] = full > 0.0 ? std::min(1.0, area[static_cast<std::size_t>(side)] / full) : 0.0;
  }
  return coverage;
}

// A quarter turn k (0–3) about z, as a rotation matrix with exact entries.
Eigen::Matrix3d quarter_turn(int k) {
  static const int c[4] = {1, 0, -1, 0}, s[4] = {0, 1, 0, -1};
  Eigen::Matrix3d r;
  r << c[k], -s[k], 0, s[k], c[k], 0, 0, 0, 1;
  return r;
}

struct Placed {
  const CatalogPartShape* shape = nullptr;
  int turn = 0;                 // quarter turns about z
  Eigen::Vector3d translation;  // mm
  Eigen::AlignedBox3d box;      // world bounding box
};

Eigen::AlignedBox3d world_box(const CatalogPartShape& shape, int turn, const Eigen::Vector3d& t) {
  const Eigen::Matrix3d r = quarter_turn(turn);
  Eigen::AlignedBox3d out;
  for (int corner = 0; corner < 8; ++corner) {
    out.extend(Eigen::Vector3d(r * shape.box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)) + t));
  }
  return out;
}

// Coverage of the world side of a placed (turned) shape: the side's normal taken back to the frame.
double coverage(const CatalogPartShape& shape, int turn, int world_side) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[axis_of(world_side)] = positive(world_side) ? 1.0 : -1.0;
  const Eigen::Vector3d local = quarter_turn(turn).transpose() * n;
  for (int side = 0; side < 6; ++side) {
    if (local[axis_of(side)] * (positive(side) ? 1.0 : -1.0) > 0.5) return shape.side_coverage[static_cast<std::size_t>(side)];
  }
  return 0.0;
}

double overlap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b, int axis) {
  return std::min(a.max()[axis], b.max()[axis]) - std::max(a.min()[axis], b.min()[axis]);
}

bool boxes_overlap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  for (int k = 0; k < 3; ++k) {
    if (overlap(a, b, k) <= kOnPlaneMm) return false;
  }
  return true;
}

class CatalogBuilder {
 public:
  CatalogBuilder(const std::vector<CatalogPartShape>& shapes, double grid_mm, std::uint64_t seed, const GeneratorOptions& options)
      : grid_(grid_mm), rng_(seed), options_(options) {
    for (const CatalogPartShape& s : shapes) {
      if (s.role == common::PartRole::member) members_.push_back(&s);
      if (common::fastens(s.role)) fasteners_.push_back(&s);
      if (s.role == common::PartRole::base) bases_.push_back(&s);
    }
  }

  std::vector<Placed> build(int n_parts) {
    start();
    int attempts = 0, restarts = 0;
    while (static_cast<int>(parts_.size()) < n_parts) {
      if (++attempts > kAttemptsPerPart * n_parts) {  // a crowded structure: start again
        if (++restarts > kRestarts) {
          throw common::InputError("catalog", "types", "no design of " + std::to_string(n_parts) +
                                                           " parts can be composed: too few solid sides to mate");
        }
        start();
        attempts = 0;
      }
      std::optional<Placed> candidate = propose();
      if (candidate && fits(candidate->box)) parts_.push_back(*candidate);
    }
    return parts_;
  }

 private:
  void start() {
    parts_.clear();
    const CatalogPartShape* first = bases_.empty() ? pick(members_) : pick(bases_);
    Placed p = place(*first, uniform_int(0, 3), Eigen::Vector3d::Zero());
    // Stand it on the table, centred on the origin.
    p = place(*first, p.turn, Eigen::Vector3d(-p.box.center().x(), -p.box.center().y(), -p.box.min().z()));
    parts_.push_back(p);
    ground_z_ = first->role == common::PartRole::base ? p.box.max().z() : 0.0;
  }

  template <class T>
  const T* pick(const std::vector<const T*>& v) {
    return v[static_cast<std::size_t>(uniform_int(0, static_cast<int>(v.size()) - 1))];
  }
  int uniform_int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

  Placed place(const CatalogPartShape& shape, int turn, const Eigen::Vector3d& t) const {
    return {&shape, turn, t, world_box(shape, turn, t)};
  }

  bool fits(const Eigen::AlignedBox3d& box) const {
    return std::none_of(parts_.begin(), parts_.end(), [&](const Placed& p) { return boxes_overlap(p.box, box); });
  }

  bool on_ground(const Placed& p) const {
    return p.shape->role == common::PartRole::member && std::abs(p.box.min().z() - ground_z_) < kOnPlaneMm;
  }

  std::vector<int> ground_members() const {
    std::vector<int> out;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      if (on_ground(parts_[i])) out.push_back(static_cast<int>(i));
    }
    return out;
  }

  std::optional<Placed> propose() {
    const std::vector<int> ground = ground_members();
    if (ground.empty()) return on_top_of_base();
    const double side = options_.end_to_side_weight + options_.end_to_end_weight + options_.side_by_side_weight;
    const double weights[] = {side, options_.across_weight, fasteners_.empty() || ground.size() < 2 ? 0.0 : options_.bracket_weight};
    std::discrete_distribution<int> move(std::begin(weights), std::end(weights));
    const int a = ground[static_cast<std::size_t>(uniform_int(0, static_cast<int>(ground.size()) - 1))];
    switch (move(rng_)) {
      case 0: return beside(a);
      case 1: return on_top(parts_[static_cast<std::size_t>(a)], true);
      default: return in_corner(ground);
    }
  }

  // The first member on a base: anywhere on its top, on the grid.
  std::optional<Placed> on_top_of_base() { return on_top(parts_.front(), false); }

  // A random member on the top face of `below`, its centre on the grid within that face.
  std::optional<Placed> on_top(const Placed& below, bool second_layer) {
    if (coverage(*below.shape, below.turn, 5) < kSolidSide) return std::nullopt;
    const CatalogPartShape& shape = *pick(members_);
    const int turn = uniform_int(0, 3);
    if (coverage(shape, turn, 4) < kSolidSide) return std::nullopt;
    const Eigen::AlignedBox3d at_origin = world_box(shape, turn, Eigen::Vector3d::Zero());
    Eigen::Vector3d centre;
    for (int k = 0; k < 2; ++k) {
      const int steps = static_cast<int>(std::floor(below.box.sizes()[k] / 2 / grid_));
      centre[k] = below.box.center()[k] + grid_ * uniform_int(-steps, steps);
    }
    centre.z() = 0.0;
    Eigen::Vector3d t = centre - at_origin.center();
    t.z() = below.box.max().z() - at_origin.min().z();
    const Placed p = place(shape, turn, t);
    if (second_layer && (overlap(p.box, below.box, 0) < kMinOverlapMm || overlap(p.box, below.box, 1) < kMinOverlapMm)) return std::nullopt;
    return p;
  }

  // A random member against one vertical side of ground member a, on the same layer: along the
  // side on the grid, or at one of the neighbour gaps from a part already against that side.
  std::optional<Placed> beside(int a) {
    const Placed& base = parts_[static_cast<std::size_t>(a)];
    const int side = uniform_int(0, 3);
    if (coverage(*base.shape, base.turn, side) < kSolidSide) return std::nullopt;
    const CatalogPartShape& shape = *pick(members_);
    const int turn = uniform_int(0, 3);
    if (coverage(shape, turn, opposite(side)) < kSolidSide) return std::nullopt;
    const Eigen::AlignedBox3d at_origin = world_box(shape, turn, Eigen::Vector3d::Zero());
    const int k = axis_of(side), u = 1 - k;
    Eigen::Vector3d t;
    t[k] = positive(side) ? base.box.max()[k] - at_origin.min()[k] : base.box.min()[k] - at_origin.max()[k];
    t.z() = base.box.min().z() - at_origin.min().z();
    const double length = at_origin.sizes()[u];
    // Grid positions of the new part's low end that leave at least one grid step of overlap.
    const int lo = static_cast<int>(std::ceil((grid_ - length) / grid_)), hi = static_cast<int>(std::floor((base.box.sizes()[u] - grid_) / grid_));
    if (lo > hi) return std::nullopt;
    double low_end = base.box.min()[u] + grid_ * uniform_int(lo, hi);
    const std::vector<int> neighbours = against(a, side);
    if (!neighbours.empty() && uniform(0, 1) < options_.near_neighbour_odds) {
      const Placed& n = parts_[static_cast<std::size_t>(neighbours[static_cast<std::size_t>(uniform_int(0, static_cast<int>(neighbours.size()) - 1))])];
      const double gap = options_.neighbour_gaps_mm[static_cast<std::size_t>(uniform_int(0, static_cast<int>(options_.neighbour_gaps_mm.size()) - 1))];
      low_end = uniform_int(0, 1) ? n.box.max()[u] + gap : n.box.min()[u] - gap - length;
    }
    t[u] = low_end - at_origin.min()[u];
    const Placed p = place(shape, turn, t);
    if (overlap(p.box, base.box, u) < kMinOverlapMm || overlap(p.box, base.box, 2) < kMinOverlapMm) return std::nullopt;
    return p;
  }

  // Parts other than a whose box lies against side of a's box.
  std::vector<int> against(int a, int side) const {
    const Placed& base = parts_[static_cast<std::size_t>(a)];
    const int k = axis_of(side);
    const double plane = positive(side) ? base.box.max()[k] : base.box.min()[k];
    std::vector<int> out;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      if (static_cast<int>(i) == a) continue;
      const Eigen::AlignedBox3d& b = parts_[i].box;
      const double face = positive(side) ? b.min()[k] : b.max()[k];
      if (std::abs(face - plane) < kOnPlaneMm && overlap(b, base.box, 1 - k) > kMinOverlapMm && overlap(b, base.box, 2) > kMinOverlapMm) {
        out.push_back(static_cast<int>(i));
      }
    }
    return out;
  }

  // A connector or fastener in a corner between two ground members, a solid side against each.
  std::optional<Placed> in_corner(const std::vector<int>& ground) {
    const CatalogPartShape& shape = *pick(fasteners_);
    const int turn = uniform_int(0, 3);
    const Eigen::AlignedBox3d at_origin = world_box(shape, turn, Eigen::Vector3d::Zero());
    std::vector<Placed> options;
    for (int a : ground) {
      for (int c : ground) {
        if (a == c) continue;
        const Placed& pa = parts_[static_cast<std::size_t>(a)];
        const Placed& pc = parts_[static_cast<std::size_t>(c)];
        if (std::abs(pa.box.min().z() - pc.box.min().z()) > kOnPlaneMm) continue;
        for (int sa = 0; sa < 2; ++sa) {       // a's side along x (sa = 0, 1), c's along y (2, 3)
          for (int sc = 2; sc < 4; ++sc) {
            if (coverage(*pa.shape, pa.turn, sa) < kSolidSide || coverage(*pc.shape, pc.turn, sc) < kSolidSide) continue;
            if (coverage(shape, turn, opposite(sa)) < kSolidSide || coverage(shape, turn, opposite(sc)) < kSolidSide) continue;
            Eigen::Vector3d t;
            t.x() = positive(sa) ? pa.box.max().x() - at_origin.min().x() : pa.box.min().x() - at_origin.max().x();
            t.y() = positive(sc) ? pc.box.max().y() - at_origin.min().y() : pc.box.min().y() - at_origin.max().y();
            t.z() = pa.box.min().z() - at_origin.min().z();
            const Placed p = place(shape, turn, t);
            if (overlap(p.box, pa.box, 1) < kMinOverlapMm || overlap(p.box, pa.box, 2) < kMinOverlapMm) continue;
            if (overlap(p.box, pc.box, 0) < kMinOverlapMm || overlap(p.box, pc.box, 2) < kMinOverlapMm) continue;
            if (fits(p.box)) options.push_back(p);
          }
        }
      }
    }
    if (options.empty()) return std::nullopt;
    return options[static_cast<std::size_t>(uniform_int(0, static_cast<int>(options.size()) - 1))];
  }

  double grid_;
  std::mt19937_64 rng_;
  GeneratorOptions options_;
  std::vector<const CatalogPartShape*> members_, fasteners_, bases_;
  std::vector<Placed> parts_;
  double ground_z_ = 0.0;
};

}  // namespace

std::string dataset_mesh_name(const common::PartCatalog& catalog, const common::PartType& type) {
  const std::filesystem::path mesh = std::filesystem::path(type.mesh).filename();
  return catalog.mesh_scale_to_mm == 1.0 ? mesh.string() : mesh.stem().string() + ".mm.obj";
}

std::vector<CatalogPartShape> catalog_part_shapes(const common::PartCatalog& catalog) {
  std::vector<CatalogPartShape> shapes;
  for (const common::PartType& t : catalog.types) {
    geometry::TriangleMesh mesh = geometry::load_mesh(catalog.mesh_file(t));
    mesh.vertices_mm *= catalog.mesh_scale_to_mm;
    CatalogPartShape s;
    s.type = t.name;
    s.role = t.role;
    s.mesh_file_name = dataset_mesh_name(catalog, t);
    for (Eigen::Index v = 0; v < mesh.vertices_mm.rows(); ++v) s.box.extend(Eigen::Vector3d(mesh.vertices_mm.row(v).transpose()));
    s.side_coverage = side_coverage(mesh, s.box);
    shapes.push_back(s);
  }
  if (catalog.names_with_role(common::PartRole::member).empty()) {
    throw common::InputError(catalog.folder.string(), "types", "the generator needs at least one member type");
  }
  return shapes;
}

geometry::Assembly generate_catalog_assembly(const std::vector<CatalogPartShape>& shapes, double grid_mm, int n_parts, std::uint64_t seed,
                                             const std::string& name, const std::string& mesh_folder_ref, const GeneratorOptions& options) {
  CatalogBuilder builder(shapes, grid_mm, seed, options);
  geometry::Assembly assembly;
  assembly.name = name;
  int members = 0, fasteners = 0, bases = 0;
  for (const Placed& p : builder.build(n_parts)) {
    geometry::AssemblyPart part;
    const common::PartRole role = p.shape->role;
    part.id = role == common::PartRole::member ? "m" + std::to_string(members++)
              : role == common::PartRole::base ? "base" + std::to_string(bases++)
                                               : "c" + std::to_string(fasteners++);
    part.type = p.shape->type;
    part.mesh_ref = mesh_folder_ref + "/" + p.shape->mesh_file_name;
    part.mesh_file = part.mesh_ref;
    part.pose = Eigen::Isometry3d::Identity();
    part.pose.linear() = quarter_turn(p.turn);
    part.pose.translation() = p.translation + Eigen::Vector3d::Zero();  // no "-0" in the file
    assembly.parts.push_back(part);
  }
  return assembly;
}

}  // namespace feasiflow::samples
