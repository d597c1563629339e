// SPDX-License-Identifier: GPL-2.0-only
// The checks of the decks' variables (deck_variables.h): forms, messages, unknown names, the table.
#include "deck_variables.h"

#include <gtest/gtest.h>

using namespace isopack;

TEST(DeckVariables, FormsAcceptTheirValuesOnly)
{
  EXPECT_EQ(value_problem("number>0", "70e9"), "");
  EXPECT_EQ(value_problem("number>0", "0"), "a number > 0");
  EXPECT_EQ(value_problem("number>0", "abc"), "a number > 0");
  EXPECT_EQ(value_problem("number>0", "1e400"), "a number > 0");    // infinite: no number
  EXPECT_EQ(value_problem("number>0", "nan"), "a number > 0");
  EXPECT_EQ(value_problem("number>=0", "0"), "");
  EXPECT_EQ(value_problem("number>=0", "-1"), "a number >= 0");
  EXPECT_EQ(value_problem("number", "-.5e-3"), "");
  EXPECT_EQ(value_problem("number(0,0.5]", "0.5"), "");
  EXPECT_EQ(value_problem("number(0,0.5]", "0"), "a number in (0, 0.5]");
  EXPECT_EQ(value_problem("number(0,0.5]", "5"), "a number in (0, 0.5]");
  EXPECT_EQ(value_problem("number[0,0.5)", "0"), "");
  EXPECT_EQ(value_problem("number[0,0.5)", "0.5"), "a number in [0, 0.5)");
  EXPECT_EQ(value_problem("integer>=2", "100"), "");
  EXPECT_EQ(value_problem("integer>=2", "1"), "an integer >= 2");
  EXPECT_EQ(value_problem("integer>=2", "1e3"), "an integer >= 2");
  EXPECT_EQ(value_problem("integer>=2", "-5"), "an integer >= 2");
  EXPECT_EQ(value_problem("A|B|C|D", "C"), "");
  EXPECT_EQ(value_problem("A|B|C|D", "E"), "one of A, B, C, D");
  EXPECT_EQ(value_problem("name", "A0"), "");
  EXPECT_EQ(value_problem("name", "A 0"), "a name of letters, digits and _");
  EXPECT_EQ(value_problem("path", ""), "a path");
  EXPECT_EQ(value_problem("file", "/nonexistent/file"), "an existing file");
  EXPECT_EQ(value_problem("file", "/"), "an existing file");    // a folder is no file (as in deckvars.py)
  EXPECT_NE(value_problem("percent", "3").find("unknown form 'percent'"), std::string::npos);
}

TEST(DeckVariables, MessagesNameTheVariableAndTheExpectedForm)
{
  const DeckVariable zeta{"zeta", "all", "number>=0", "damping"};
  EXPECT_EQ(variable_message("assemble.lmp", zeta, "0.3"), "");
  EXPECT_EQ(variable_message("assemble.lmp", zeta, "abc"), "assemble.lmp: zeta must be a number >= 0 (got 'abc')");
  EXPECT_EQ(variable_message("assemble.lmp", {"E", "all", "number>0", ""}, "1e400"),
            "assemble.lmp: E must be a number > 0 (got '1e400': out of the range of a double)");
  EXPECT_EQ(variable_message("cycle.lmp", {"start", "cycle.lmp", "file", ""}, "/no/such.restart"),
            "cycle.lmp: input file /no/such.restart (-var start) does not exist");
}

TEST(DeckVariables, UnknownNamesAreNamedWithTheClosestKnownOne)
{
  std::string error;
  const auto table = parse_variable_table("# comment\nzeta\tall\tnumber>=0\tdamping\n"
                                          "imax\tassemble.lmp\tnumber>0\tcap\nmu\tcycle.lmp\tnumber>=0\tfriction\n",
                                          error);
  ASSERT_EQ(error, "");
  ASSERT_EQ(table.size(), 3u);
  EXPECT_TRUE(used_by(table[0], "cycle.lmp") && used_by(table[1], "assemble.lmp") && !used_by(table[1], "cycle.lmp"));
  const std::string typo = unknown_message("assemble.lmp", "zeeta", "0.3", table);
  EXPECT_NE(typo.find("unknown variable 'zeeta' (-var zeeta 0.3); did you mean 'zeta'?"), std::string::npos) << typo;
  EXPECT_NE(typo.find("The variables of assemble.lmp: zeta imax"), std::string::npos) << typo;
  const std::string other = unknown_message("assemble.lmp", "mu", "0.3", table);
  EXPECT_NE(other.find("it is a variable of cycle.lmp, not of this deck"), std::string::npos) << other;
  EXPECT_EQ(unknown_message("cycle.lmp", "frobnicate", "1", table).find("did you mean"), std::string::npos);
}

TEST(DeckVariables, MalformedTableIsAnError)
{
  std::string error;
  EXPECT_TRUE(parse_variable_table("zeta all number>=0\n", error).empty());
  EXPECT_NE(error.find("line 1: expected 4 tab-separated fields"), std::string::npos);
}
