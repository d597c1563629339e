// SPDX-License-Identifier: GPL-2.0-only
#include "reference_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mpi.h>
#include <sstream>
#include <stdexcept>

namespace isopack_test {

namespace {

// 17 significant digits (round trip of a double) with a '.', so that YAML readers see floats
std::string exact(double value)
{
  char text[40];
  std::snprintf(text, sizeof text, "%.16e", value);
  return text;
}

std::string list(const std::vector<double> &values)
{
  std::string text = "[";
  for (size_t k = 0; k < values.size(); ++k) text += (k ? ", " : "") + exact(values[k]);
  return text + "]";
}

void write_quantity(std::ofstream &out, const Quantity &quantity)
{
  if (quantity.per_atom.empty()) {
    out << quantity.name << ": " << list(quantity.values) << "\n";
    return;
  }
  out << quantity.name << ": |\n";
  for (const auto &[id, row] : quantity.per_atom)
    out << "  " << id << " " << exact(row[0]) << " " << exact(row[1]) << " " << exact(row[2]) << "\n";
}

std::vector<double> parse_list(const std::string &text, const std::string &where)
{
  if (text.size() < 2 || text.front() != '[' || text.back() != ']')
    throw std::runtime_error(where + ": expected [numbers], got '" + text + "'");
  std::string inner = text.substr(1, text.size() - 2);
  std::replace(inner.begin(), inner.end(), ',', ' ');
  std::istringstream words(inner);
  std::vector<double> values;
  for (double value; words >> value;) values.push_back(value);
  return values;
}

void parse_row(const std::string &line, Quantity &quantity, const std::string &where)
{
  std::istringstream words(line);
  long id = 0;
  Vec3 row{};
  if (!(words >> id >> row[0] >> row[1] >> row[2])) throw std::runtime_error(where + ": expected 'ID x y z'");
  quantity.per_atom[id] = row;
}

// The scale a quantity's numbers are held to: its largest magnitude.
double largest_magnitude(const Quantity &quantity)
{
  double largest = 0.0;
  for (double value : quantity.values) largest = std::max(largest, std::fabs(value));
  for (const auto &entry : quantity.per_atom)
    for (double value : entry.second) largest = std::max(largest, std::fabs(value));
  return largest;
}

// Compares one number against reference +- relative * scale, scale = max(|reference|, floor).
void compare_number(const std::string &what, double reference, double measured, double scale,
                    const Tolerance &tolerance, Comparison &result, std::vector<std::string> &failures)
{
  const double difference = std::fabs(measured - reference);
  const double relative = scale > 0.0 ? difference / scale : (difference > 0.0 ? INFINITY : 0.0);
  if (!(relative <= result.worst)) {    // NaN too
    result.worst = relative;
    result.worst_at = what;
  }
  if (relative <= tolerance.relative) return;
  char text[240];
  std::snprintf(text, sizeof text, "%s: reference %.16e, measured %.16e, difference %.3e > allowed %.3e",
                what.c_str(), reference, measured, difference, tolerance.relative * scale);
  failures.push_back(text);
}

std::string count_mismatch(const Quantity &reference, const Quantity &measured)
{
  const size_t expected = reference.values.size() + reference.per_atom.size();
  const size_t found = measured.values.size() + measured.per_atom.size();
  if (expected == found && reference.per_atom.empty() == measured.per_atom.empty()) return "";
  return reference.name + ": " + std::to_string(expected) + " entries in the reference, " + std::to_string(found) +
      " measured";
}

void compare_quantity(const Quantity &reference, const Quantity &measured, const Tolerance &tolerance,
                      size_t limit, Comparison &result)
{
  const double floor = tolerance.floor * largest_magnitude(reference);
  auto scale = [&](double value) { return std::max(std::fabs(value), floor); };
  std::vector<std::string> failures;
  if (const auto mismatch = count_mismatch(reference, measured); !mismatch.empty()) failures.push_back(mismatch);
  for (size_t k = 0; k < std::min(reference.values.size(), measured.values.size()); ++k)
    compare_number(reference.values.size() == 1 ? reference.name : reference.name + "[" + std::to_string(k) + "]",
                   reference.values[k], measured.values[k], scale(reference.values[k]), tolerance, result, failures);
  for (const auto &[id, row] : reference.per_atom) {
    const auto found = measured.per_atom.find(id);
    if (found == measured.per_atom.end()) {
      failures.push_back(reference.name + " of atom " + std::to_string(id) + ": not measured");
      continue;
    }
    for (int k = 0; k < 3; ++k)
      compare_number(reference.name + " of atom " + std::to_string(id) + ", " + "xyz"[k], row[k],
                     found->second[k], scale(row[k]), tolerance, result, failures);
  }
  const size_t shown = std::min(failures.size(), limit);
  result.failures.insert(result.failures.end(), failures.begin(), failures.begin() + shown);
  if (failures.size() > shown)
    result.failures.push_back(reference.name + ": " + std::to_string(failures.size() - shown) +
                              " more out of tolerance");
}

}    // namespace

const Quantity *ReferenceData::find(const std::string &name) const
{
  for (const auto &quantity : quantities)
    if (quantity.name == name) return &quantity;
  return nullptr;
}

void write_reference(const std::string &path, const ReferenceData &data, const std::string &comment)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("cannot write " + path);
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "#" << (line.empty() ? "" : " ") << line << "\n";
    out << "---\nlammps_version: " << data.lammps_version << "\n";
    for (const auto &quantity : data.quantities) write_quantity(out, quantity);
    out << "...\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

ReferenceData read_reference(const std::string &path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  ReferenceData data;
  bool in_table = false;    // reading the rows of the last quantity
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    const std::string where = path + ":" + std::to_string(++number);
    if (line.empty() || line[0] == '#' || line == "---" || line == "...") continue;
    if (line.rfind("  ", 0) == 0) {
      if (!in_table) throw std::runtime_error(where + ": a row outside a table");
      parse_row(line, data.quantities.back(), where);
      continue;
    }
    const auto colon = line.find(": ");
    if (colon == std::string::npos) throw std::runtime_error(where + ": expected 'name: value'");
    const std::string name = line.substr(0, colon), value = line.substr(colon + 2);
    in_table = value == "|";
    if (name == "lammps_version") data.lammps_version = value;
    else if (in_table) data.quantities.push_back({name, {}, {}});
    else data.quantities.push_back({name, parse_list(value, where), {}});
  }
  return data;
}

Comparison compare(const ReferenceData &reference, const ReferenceData &measured, const Tolerance &tolerance,
                   size_t limit)
{
  Comparison result;
  for (const auto &quantity : reference.quantities) {
    const Quantity *found = measured.find(quantity.name);
    if (!found) result.failures.push_back(quantity.name + ": in the reference, not measured");
    else compare_quantity(quantity, *found, tolerance, limit, result);
  }
  for (const auto &quantity : measured.quantities)
    if (!reference.find(quantity.name))
      result.failures.push_back(quantity.name + ": measured, not in the reference");
  return result;
}

}    // namespace isopack_test
