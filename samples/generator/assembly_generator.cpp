#include "samples/generator/assembly_generator.h"

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <random>

#include "common/part_types.h"
#include "samples/catalog/part_catalog.h"

namespace feasiflow::samples {

namespace {

constexpr double kSection = 40.0;  // profile cross-section and bracket size (mm)

// A placed part, as the generator sees it: axis-aligned bounds and, for profiles, the axis.
struct Placed {
  std::string type;
  bool profile = true;
  int axis = 0;              // profiles: 0 along x, 1 along y
  double length = 0.0;
  Eigen::Vector3d centre;    // profiles: centre of the bottom face; brackets: the outer corner
  double angle_deg = 0.0;
  Eigen::AlignedBox3d box;
};

Eigen::AlignedBox3d profile_box(int axis, double length, const Eigen::Vector3d& c) {
  Eigen::Vector3d half(axis == 0 ? length / 2 : kSection / 2, axis == 0 ? kSection / 2 : length / 2, 0);
  return Eigen::AlignedBox3d(c - half, c + half + Eigen::Vector3d(0, 0, kSection));
}

Placed make_profile(double length, int axis, const Eigen::Vector3d& c) {
  Placed p;
  p.type = length > 250 ? common::part_type::profile_300 : common::part_type::profile_200;
  p.axis = axis;
  p.length = length;
  p.centre = c;
  p.angle_deg = axis == 0 ? 0.0 : 90.0;
  p.box = profile_box(axis, length, c);
  return p;
}

// A bracket with its outer corner at c, legs reaching into the quadrant (sx, sy).
Placed make_bracket(const Eigen::Vector3d& c, int sx, int sy) {
  Placed b;
  b.type = common::part_type::angle_bracket;
  b.profile = false;
  b.centre = c;
  b.angle_deg = sx > 0 ? (sy > 0 ? 0.0 : -90.0) : (sy > 0 ? 90.0 : 180.0);
  const Eigen::Vector3d far = c + Eigen::Vector3d(sx * kSection, sy * kSection, kSection);
  b.box = Eigen::AlignedBox3d(c.cwiseMin(far), c.cwiseMax(far));
  return b;
}

bool overlaps(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const double eps = 0.01;
  return (a.min().array() < b.max().array() - eps).all() && (b.min().array() < a.max().array() - eps).all();
}

class Builder {
 public:
  Builder(std::uint64_t seed, const GeneratorOptions& options) : rng_(seed), options_(options) {}

  std::vector<Placed> build(int n_parts) {
    parts_.push_back(make_profile(pick_length(), uniform_int(0, 1), Eigen::Vector3d::Zero()));
    int attempts = 0;
    while (static_cast<int>(parts_.size()) < n_parts) {
      if (++attempts > 2000) {  // a crowded structure: start again from a new first profile
        parts_.assign(1, make_profile(pick_length(), uniform_int(0, 1), Eigen::Vector3d::Zero()));
        joints_.clear();
        attempts = 0;
      }
      std::optional<Placed> candidate = propose();
      if (candidate && fits(*candidate)) {
        parts_.push_back(*candidate);
        if (pending_joint_) joints_.push_back(*pending_joint_);
      }
      pending_joint_.reset();
    }
    return parts_;
  }

 private:
  // An end-to-side joint: profile `end` has its end cap on the lateral face of profile `base`.
  struct Joint {
    int base, end;
    int towards;  // +1 / -1: which way the end profile leaves the base's face
  };

  double pick_length() { return uniform_int(0, 1) ? 300.0 : 200.0; }
  int uniform_int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int sign() { return uniform_int(0, 1) ? 1 : -1; }

  bool fits(const Placed& candidate) const {
    for (const Placed& p : parts_) {
      if (overlaps(p.box, candidate.box)) return false;
    }
    return true;
  }

  std::vector<int> profiles_on_layer(double z) const {
    std::vector<int> out;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      if (parts_[i].profile && std::abs(parts_[i].centre.z() - z) < 1e-9) out.push_back(static_cast<int>(i));
    }
    return out;
  }

  // A profile of the ground layer (the first part always is one).
  int random_profile() {
    const std::vector<int> profiles = profiles_on_layer(0.0);
    return profiles[static_cast<std::size_t>(uniform_int(0, static_cast<int>(profiles.size()) - 1))];
  }

  std::optional<Placed> propose() {
    const double weights[] = {joints_.empty() ? 0.0 : options_.bracket_weight, options_.end_to_side_weight,
                              options_.end_to_end_weight, options_.side_by_side_weight, options_.across_weight};
    std::discrete_distribution<int> move(std::begin(weights), std::end(weights));
    switch (move(rng_)) {
      case 0: return bracket();
      case 1: return end_to_side();
      case 2: return end_to_end();
      case 3: return side_by_side();
      default: return across();
    }
  }

  // A new profile perpendicular to a base profile, its end cap on one of the base's side faces, at
  // a grid position along the base (or at a chosen gap beside an earlier joint on that face).
  std::optional<Placed> end_to_side() {
    const int b = random_profile();
    const Placed& base = parts_[static_cast<std::size_t>(b)];
    const int side = sign();
    const double length = pick_length();
    const int along = base.axis, across = 1 - base.axis;
    double t = 20.0 * uniform_int(-static_cast<int>(base.length / 40.0) + 1, static_cast<int>(base.length / 40.0) - 1);
    for (const Joint& j : joints_) {
      if (j.base == b && j.towards == side && uniform(0, 1) < options_.near_neighbour_odds) {
        const double gap = options_.neighbour_gaps_mm[static_cast<std::size_t>(
            uniform_int(0, static_cast<int>(options_.neighbour_gaps_mm.size()) - 1))];
        t = parts_[static_cast<std::size_t>(j.end)].centre[along] - base.centre[along] + sign() * (kSection + gap);
        break;
      }
    }
    if (std::abs(t) > base.length / 2 - kSection / 2) return std::nullopt;
    Eigen::Vector3d c = base.centre;
    c[along] += t;
    c[across] += side * (kSection / 2 + length / 2);
    pending_joint_ = Joint{b, static_cast<int>(parts_.size()), side};
    return make_profile(length, across, c);
  }

  std::optional<Placed> end_to_end() {
    const Placed& base = parts_[static_cast<std::size_t>(random_profile())];
    const double length = pick_length();
    Eigen::Vector3d c = base.centre;
    c[base.axis] += sign() * (base.length / 2 + length / 2);
    return make_profile(length, base.axis, c);
  }

  // Parallel to a profile, face to face, shifted along it on the grid (at least 40 mm overlap).
  std::optional<Placed> side_by_side() {
    const Placed& base = parts_[static_cast<std::size_t>(random_profile())];
    const double length = pick_length();
    const double reach = (base.length + length) / 2 - kSection;
    Eigen::Vector3d c = base.centre;
    c[base.axis] += 20.0 * uniform_int(-static_cast<int>(reach / 20.0), static_cast<int>(reach / 20.0));
    c[1 - base.axis] += sign() * kSection;
    return make_profile(length, base.axis, c);
  }

  // Across a ground-layer profile, resting on it.
  std::optional<Placed> across() {
    const Placed& base = parts_[static_cast<std::size_t>(random_profile())];
    const double length = pick_length();
    Eigen::Vector3d c = base.centre;
    c[base.axis] += 20.0 * uniform_int(-static_cast<int>(base.length / 40.0) + 1, static_cast<int>(base.length / 40.0) - 1);
    c[1 - base.axis] += 20.0 * uniform_int(-static_cast<int>(length / 40.0) + 1, static_cast<int>(length / 40.0) - 1);
    c.z() = kSection;
    return make_profile(length, 1 - base.axis, c);
  }

  // A bracket in one of the two inner corners of an end-to-side joint.
  std::optional<Placed> bracket() {
    const Joint& j = joints_[static_cast<std::size_t>(uniform_int(0, static_cast<int>(joints_.size()) - 1))];
    const Placed& base = parts_[static_cast<std::size_t>(j.base)];
    const Placed& end = parts_[static_cast<std::size_t>(j.end)];
    const int along = base.axis, across = 1 - base.axis;
    const int side = sign();
    Eigen::Vector3d corner = end.centre;
    corner[across] = base.centre[across] + j.towards * kSection / 2;  // on the base's face
    corner[along] = end.centre[along] + side * kSection / 2;          // on the end profile's side
    int s[2];
    s[along] = side;
    s[across] = j.towards;
    return make_bracket(corner, s[0], s[1]);
  }

  std::mt19937_64 rng_;
  GeneratorOptions options_;
  std::vector<Placed> parts_;
  std::vector<Joint> joints_;
  std::optional<Joint> pending_joint_;
};

}  // namespace

geometry::Assembly generate_assembly(int n_parts, std::uint64_t seed, const std::string& name,
                                     const std::string& mesh_folder_ref, const GeneratorOptions& options) {
  Builder builder(seed, options);
  geometry::Assembly assembly;
  assembly.name = name;
  int profiles = 0, brackets = 0;
  for (const Placed& p : builder.build(n_parts)) {
    geometry::AssemblyPart part;
    part.id = p.profile ? "p" + std::to_string(profiles++) : "b" + std::to_string(brackets++);
    part.type = p.type;
    part.mesh_ref = mesh_folder_ref + "/" + catalog_mesh_file_name(p.type);
    part.mesh_file = part.mesh_ref;
    part.pose = Eigen::Translation3d(p.centre) * Eigen::AngleAxisd(p.angle_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ());
    // Exact zeros and ones for the quarter turns, so that files are clean and identical everywhere.
    part.pose.linear() = part.pose.linear().array().round().matrix();
    assembly.parts.push_back(part);
  }
  return assembly;
}

}  // namespace feasiflow::samples
