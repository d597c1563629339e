// SPDX-License-Identifier: GPL-2.0-only
// The command check_variables inside LAMMPS: the decks' table, unknown names and bad values stop
// every rank together with the message of deck_variables.h; good values pass.
#include "lammps_session.h"

#include <gtest/gtest.h>

using isopack_test::LammpsSession;

namespace {

std::string check(const std::string &variables, const std::string &deck = "assemble.lmp")
{
  LammpsSession session;
  session.commands(variables);
  return session.error_of("check_variables " + deck + " " + isopack_test::source_path("lammps-inputs/variables.tsv"));
}

}    // namespace

TEST(CheckVariables, KnownNamesWithGoodValuesPass)
{
  EXPECT_EQ(check("variable zeta index 0.3\nvariable n index 100\nvariable protocol index D\n"), "");
  EXPECT_EQ(check("variable imax_up index 2e-3\nvariable broken_stress index 1\n", "cycle.lmp"), "");
}

TEST(CheckVariables, UnknownNamesAndBadValuesStop)
{
  EXPECT_NE(check("variable zeeta index 0.3\n").find("assemble.lmp: unknown variable 'zeeta' (-var zeeta 0.3); did "
                                                     "you mean 'zeta'?"),
            std::string::npos);
  EXPECT_NE(check("variable imax index 1e-3\n", "cycle.lmp").find("it is a variable of assemble.lmp, not of this deck"),
            std::string::npos);
  EXPECT_NE(check("variable zeta index abc\n").find("assemble.lmp: zeta must be a number >= 0 (got 'abc')"),
            std::string::npos);
  EXPECT_NE(check("variable E index 1e400\n").find("E must be a number > 0 (got '1e400': out of the range of a double)"),
            std::string::npos);
  EXPECT_NE(check("variable n index 1e3\n").find("n must be an integer >= 10 (got '1e3')"), std::string::npos);
  EXPECT_NE(check("variable start index /nonexistent.restart\n", "cycle.lmp")
                .find("input file /nonexistent.restart (-var start) does not exist"),
            std::string::npos);
  LammpsSession session;
  EXPECT_NE(session.error_of("check_variables assemble.lmp /nonexistent/variables.tsv").find("cannot be read"),
            std::string::npos);
  EXPECT_NE(session.error_of("check_variables assemble.lmp").find("expected 'check_variables DECK TABLE'"),
            std::string::npos);
}

// One rule for nu, that of pair_coeff gran/hertz/mindlin (-1 < nu <= 1/2, doc/pair_gran_hertz_mindlin.md):
// the decks refuse what the pair style refuses, in the same words, and accept what it accepts.
TEST(CheckVariables, PoissonRatioIsThePairStylesRule)
{
  EXPECT_EQ(check("variable nu index 0.5\n"), "");
  EXPECT_EQ(check("variable nu index -0.2\n"), "");
  EXPECT_NE(check("variable nu index 0.6\n").find("nu must be a number in (-1, 0.5] (got '0.6')"), std::string::npos);
  EXPECT_NE(check("variable nu index -1\n").find("nu must be a number in (-1, 0.5] (got '-1')"), std::string::npos);
}
