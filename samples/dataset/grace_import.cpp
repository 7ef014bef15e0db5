#include "samples/dataset/grace_import.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/input_error.h"
#include "common/part_types.h"
#include "samples/catalog/part_catalog.h"

namespace feasiflow::samples {

using common::InputError;

namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> fields;
  std::stringstream stream(s);
  std::string field;
  while (std::getline(stream, field, separator)) fields.push_back(trim(field));
  if (!s.empty() && s.back() == separator) fields.push_back("");
  return fields;
}

double parse_number(const std::string& text, const std::string& file, const std::string& field) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    if (!std::isfinite(value)) throw InputError(file, field, "'" + text + "' is NaN or Inf");
    return value;
  } catch (const std::logic_error&) {
    throw InputError(file, field, "'" + text + "' is not a number");
  }
}

std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot open file");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(trim(line));
  return lines;
}

// Sequences, one per non-empty line, part names separated by commas.
std::vector<std::vector<std::string>> read_sequences(const std::filesystem::path& file,
                                                     const std::set<std::string>& parts) {
  std::vector<std::vector<std::string>> sequences;
  const std::vector<std::string> lines = read_lines(file);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::string where = "line " + std::to_string(i + 1);
    std::vector<std::string> sequence;
    std::set<std::string> seen;
    for (const std::string& name : split(lines[i], ',')) {
      if (parts.count(name) == 0) throw InputError(file.string(), where, "unknown part '" + name + "'");
      if (!seen.insert(name).second) throw InputError(file.string(), where, "part '" + name + "' appears twice");
      sequence.push_back(name);
    }
    sequences.push_back(std::move(sequence));
  }
  return sequences;
}

}  // namespace

geometry::Assembly import_grace_assembly(const std::filesystem::path& folder,
                                         const std::string& parts_folder_ref) {
  const std::filesystem::path spec = folder / "assembly.spec";
  const std::string spec_name = spec.string();
  const std::vector<std::string> lines = read_lines(spec);
  std::vector<std::string> content;
  std::vector<std::size_t> line_number;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!lines[i].empty()) {
      content.push_back(lines[i]);
      line_number.push_back(i + 1);
    }
  }
  if (content.size() < 2 || content.front() != "begin Pieces" || content.back() != "end Pieces") {
    throw InputError(spec_name, "", "expected 'begin Pieces' … 'end Pieces'");
  }
  if (content.size() == 2) throw InputError(spec_name, "", "no pieces");

  geometry::Assembly assembly;
  assembly.name = folder.filename().string();
  if (assembly.name.empty()) assembly.name = folder.parent_path().filename().string();
  std::map<std::string, const common::PartType*> type_of_part;
  std::set<std::string> names;
  for (std::size_t i = 1; i + 1 < content.size(); ++i) {
    const std::string where = "line " + std::to_string(line_number[i]);
    std::istringstream fields(content[i]);
    std::string name, raw_type, matrix, extra;
    if (!(fields >> name >> raw_type >> matrix) || (fields >> extra)) {
      throw InputError(spec_name, where, "expected '<part_name> <part_type> <matrix>'");
    }
    const common::PartType* type = common::part_type_of_grace_name(raw_type);
    if (type == nullptr) throw InputError(spec_name, where, "unknown part type '" + raw_type + "'");
    if (!names.insert(name).second) throw InputError(spec_name, where, "duplicate part '" + name + "'");
    const std::vector<std::string> rows = split(matrix, '&');
    if (rows.size() != 4) throw InputError(spec_name, where, "matrix must have 4 rows separated by '&'");
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      const std::vector<std::string> values = split(rows[r], ';');
      if (values.size() != 4) throw InputError(spec_name, where, "matrix row must have 4 numbers separated by ';'");
      for (int c = 0; c < 4; ++c) m(r, c) = parse_number(values[c], spec_name, where);
    }
    geometry::AssemblyPart part;
    part.id = name;
    part.type = type->name;
    part.mesh_ref = parts_folder_ref + "/" + catalog_mesh_file_name(type->name);
    part.mesh_file = part.mesh_ref;
    part.pose = geometry::rigid_transform_from_matrix(m, spec_name, where + " matrix");
    type_of_part[name] = type;
    assembly.parts.push_back(std::move(part));
  }

  const std::filesystem::path distances = folder / "distances.csv";
  const std::vector<std::string> distance_lines = read_lines(distances);
  auto check_surface = [&](const std::string& text, const std::string& where) {
    const auto at = text.rfind("_surface_");
    if (at == std::string::npos) throw InputError(distances.string(), where, "'" + text + "' is not <part>_surface_<k>");
    const std::string part = text.substr(0, at);
    if (type_of_part.count(part) == 0) throw InputError(distances.string(), where, "unknown part '" + part + "'");
    const std::string k = text.substr(at + 9);
    const int count = type_of_part.at(part)->grace_surface_count;
    if (k.empty() || k.size() > 3 || k.find_first_not_of("0123456789") != std::string::npos || std::stoi(k) < 1 ||
        std::stoi(k) > count) {
      throw InputError(distances.string(), where, "no surface '" + text + "' on a " + type_of_part.at(part)->grace_name);
    }
    return part;
  };
  for (std::size_t i = 0; i < distance_lines.size(); ++i) {
    if (distance_lines[i].empty()) continue;
    const std::string where = "line " + std::to_string(i + 1);
    const std::vector<std::string> fields = split(distance_lines[i], ',');
    if (fields.size() != 3) throw InputError(distances.string(), where, "expected '<surface>,<surface>,<distance>'");
    if (check_surface(fields[0], where) == check_surface(fields[1], where)) {
      throw InputError(distances.string(), where, "both surfaces belong to one part");
    }
    if (parse_number(fields[2], distances.string(), where) < 0) {
      throw InputError(distances.string(), where, "negative distance");
    }
  }

  geometry::AssemblyLabel label;
  label.sequences = read_sequences(folder / "solutions.csv", names);
  for (const auto& sequence : label.sequences) {
    if (sequence.size() != names.size()) {
      throw InputError((folder / "solutions.csv").string(), "", "a solution does not place every part");
    }
  }
  label.feasible = !label.sequences.empty();
  const std::filesystem::path partial = folder / "inter_solutions.csv";
  if (!label.feasible && std::filesystem::exists(partial)) label.sequences = read_sequences(partial, names);
  assembly.label = std::move(label);
  return assembly;
}

}  // namespace feasiflow::samples
