// SPDX-License-Identifier: GPL-2.0-only
#include "outputs_file.h"

#include "lammps_session.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace isopack_test {

namespace {

// the file's variables by name, and its leading comment
std::map<std::string, int> read_outputs_file(std::ifstream &file, std::string &header)
{
  std::map<std::string, int> in_file;
  for (std::string text; std::getline(file, text);) {
    std::istringstream words(text);
    std::string command, name, style;
    int index = 0;
    if (text.rfind("#", 0) == 0) header += text + "\n";
    else if (words >> command >> name >> style >> index && command == "variable" && style == "string")
      in_file[name] = index;
  }
  return in_file;
}

}    // namespace

void expect_outputs_file(const std::string &relative, const std::string &prefix, const std::vector<OutputName> &names)
{
  std::ifstream file(source_path(relative));
  ASSERT_TRUE(file.good()) << relative;
  std::string header;
  const auto in_file = read_outputs_file(file, header);
  size_t width = 0;
  for (const auto &output : names) width = std::max(width, prefix.size() + output.name.size() + 1);
  std::map<std::string, int> expected;
  std::string body;
  for (const auto &output : names) {
    expected[prefix + output.name] = output.index;
    char text[120];
    std::snprintf(text, sizeof text, "variable %-*s string %d\n", static_cast<int>(width),
                  (prefix + output.name).c_str(), output.index);
    body += text;
  }
  EXPECT_EQ(in_file, expected) << relative << " should be:\n" << header << body;
}

}    // namespace isopack_test
