// SPDX-License-Identifier: GPL-2.0-only
// The files of lammps-inputs/ that name a style's outputs as LAMMPS variables (cell_outputs.lmp,
// fabric_outputs.lmp: `variable PREFIX_NAME string INDEX`), checked against the style's names
// table (press_quasistatic_outputs.h, fabric_outputs.h).
#ifndef ISOPACK_TEST_OUTPUTS_FILE_H
#define ISOPACK_TEST_OUTPUTS_FILE_H

#include <string>
#include <vector>

namespace isopack_test {

struct OutputName {
  int index;
  std::string name;
};

// a style's table ({index, name} entries) as OutputNames
template <typename Table> std::vector<OutputName> output_names(const Table &table)
{
  std::vector<OutputName> names;
  for (const auto &entry : table) names.push_back({entry.index, entry.name});
  return names;
}

// The file (relative to the source tree) defines exactly the variables prefix + name = index of the
// table; otherwise a test failure that prints the file as it should be (paste it over the old one).
void expect_outputs_file(const std::string &relative, const std::string &prefix, const std::vector<OutputName> &names);

}    // namespace isopack_test

#endif
