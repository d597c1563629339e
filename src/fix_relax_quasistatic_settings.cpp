// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: fix relax/quasistatic (doc/fix_relax_quasistatic.md): its arguments (the constructor,
   through KeywordParser: the scheme and its value, then a table of keywords, a small function each).
------------------------------------------------------------------------- */

#include "fix_relax_quasistatic.h"

#include "atom.h"
#include "error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <string>
#include <utility>

using namespace LAMMPS_NS;

namespace {

const char *const USAGE =
    "expected 'fix ID group relax/quasistatic paper | drag c contact t_c | fire | cundall c' "
    "followed by keywords [gate v_name] [dtmax f] [alpha a] [delay N] (doc/fix_relax_quasistatic.md)";

using InRange = bool (*)(double);

// The ranges of the numbers the fix reads; a NaN is in none of them.
bool is_positive(double value) { return value > 0.0 && std::isfinite(value); }
bool is_in_unit_interval(double value) { return value > 0.0 && value < 1.0; }    // (0, 1)
bool is_at_least_one(double value) { return value >= 1.0 && std::isfinite(value); }

// text read as a number into value; false if it is none or out of range
bool read_number(const std::string &text, InRange in_range, double &value)
{
  if (!utils::is_double(text)) return false;
  value = std::strtod(text.c_str(), nullptr);
  return in_range(value);
}

}    // namespace

// The constructor's words after the style name: the scheme, its own value (drag, cundall), then
// keyword-value pairs, read into the fix's settings. A nested class, so that it may set the fix's
// private settings while the fix's header only declares it.
class FixRelaxQuasistatic::KeywordParser {
 public:
  KeywordParser(FixRelaxQuasistatic &fix, int narg, char **arg) : fix(fix), error(fix.error), narg(narg), arg(arg) {}
  void parse();

 private:
  FixRelaxQuasistatic &fix;
  Error *error;
  const int narg;
  char **const arg;
  int iarg = 4;    // the word being read; arg[3] is the scheme

  void parse_scheme();
  void parse_scheme_value();
  double scheme_value(const char *what, const char *form, InRange in_range);
  void parse_keyword();
  double number(const std::string &value, const char *form, InRange in_range) const;
  [[noreturn]] void refuse(const std::string &value, const char *form) const;
  void require_fire() const;
  void parse_contact(const std::string &value);
  void parse_gate(const std::string &value);
  void parse_dtmax(const std::string &value);
  void parse_alpha(const std::string &value);
  void parse_delay(const std::string &value);
  void check_settings() const;
};

void FixRelaxQuasistatic::KeywordParser::parse()
{
  parse_scheme();
  parse_scheme_value();
  while (iarg < narg) parse_keyword();
  check_settings();
}

void FixRelaxQuasistatic::KeywordParser::parse_scheme()
{
  if (narg < 4) error->all(FLERR, "fix relax/quasistatic: no scheme given; {}", USAGE);
  if (!isopack::parse_relax_scheme(arg[3], fix.scheme))
    error->all(FLERR, "fix relax/quasistatic: unknown scheme '{}'; the scheme is one of paper, drag, fire, cundall; {}",
               arg[3], USAGE);
}

// drag's rate (in 1 / contact time) and cundall's coefficient come right after the scheme, without a keyword
void FixRelaxQuasistatic::KeywordParser::parse_scheme_value()
{
  if (fix.scheme == isopack::RelaxScheme::drag)
    fix.strength = scheme_value("its rate", "a number > 0, in 1 / contact time", is_positive);
  if (fix.scheme == isopack::RelaxScheme::cundall)
    fix.strength = scheme_value("its coefficient", "a number in (0, 1)", is_in_unit_interval);
}

double FixRelaxQuasistatic::KeywordParser::scheme_value(const char *what, const char *form, InRange in_range)
{
  if (iarg >= narg) error->all(FLERR, "fix relax/quasistatic: {} needs {} ({}); {}", arg[3], what, form, USAGE);
  const char *text = arg[iarg];
  double value = 0.0;
  if (!read_number(text, in_range, value))
    error->all(FLERR, "fix relax/quasistatic: {} expects {} ({}), got '{}'", arg[3], what, form, text);
  iarg++;
  return value;
}

// One keyword and its value, at iarg.
void FixRelaxQuasistatic::KeywordParser::parse_keyword()
{
  using Parse = void (KeywordParser::*)(const std::string &);
  static const std::pair<const char *, Parse> KEYWORDS[] = {
      {"contact", &KeywordParser::parse_contact}, {"gate", &KeywordParser::parse_gate},
      {"dtmax", &KeywordParser::parse_dtmax},     {"alpha", &KeywordParser::parse_alpha},
      {"delay", &KeywordParser::parse_delay},
  };
  const char *key = arg[iarg];
  // every keyword takes one value: a missing one is reported before an unknown keyword
  if (iarg + 1 >= narg) error->all(FLERR, "fix relax/quasistatic: keyword '{}' needs a value; {}", key, USAGE);
  const auto *known = std::find_if(std::begin(KEYWORDS), std::end(KEYWORDS),
                                   [key](const auto &keyword) { return strcmp(keyword.first, key) == 0; });
  if (known == std::end(KEYWORDS)) error->all(FLERR, "fix relax/quasistatic: unknown keyword '{}'; {}", key, USAGE);
  (this->*known->second)(arg[iarg + 1]);
  iarg += 2;
}

// The keyword's value as a number of the given form, refused if it is no number or out of range.
double FixRelaxQuasistatic::KeywordParser::number(const std::string &value, const char *form, InRange in_range) const
{
  double read = 0.0;
  if (!read_number(value, in_range, read)) refuse(value, form);
  return read;
}

void FixRelaxQuasistatic::KeywordParser::refuse(const std::string &value, const char *form) const
{
  error->all(FLERR, "fix relax/quasistatic: {} expects {}, got '{}'", arg[iarg], form, value);
}

// FIRE's parameters given to another scheme would be ignored without a word
void FixRelaxQuasistatic::KeywordParser::require_fire() const
{
  if (fix.scheme != isopack::RelaxScheme::fire)
    error->all(FLERR, "fix relax/quasistatic: keyword '{}' is a parameter of the scheme fire, not of {}", arg[iarg],
               arg[3]);
}

// contact t_c or contact v_name: the binary contact duration, drag's unit of time
void FixRelaxQuasistatic::KeywordParser::parse_contact(const std::string &value)
{
  if (utils::strmatch(value, "^v_"))
    fix.contact_variable = value.substr(2);
  else
    fix.contact_time = number(value, "a time > 0 or v_name", is_positive);
}

// gate v_name
void FixRelaxQuasistatic::KeywordParser::parse_gate(const std::string &value)
{
  if (!utils::strmatch(value, "^v_")) refuse(value, "v_name (an equal-style variable)");
  fix.gate_variable = value.substr(2);
}

// dtmax f: FIRE's largest time step, in units of the time step at set-up
void FixRelaxQuasistatic::KeywordParser::parse_dtmax(const std::string &value)
{
  require_fire();
  fix.fire_parameters.dt_max = number(value, "a number >= 1 (times the time step at set-up)", is_at_least_one);
}

// alpha a: FIRE's starting mixing
void FixRelaxQuasistatic::KeywordParser::parse_alpha(const std::string &value)
{
  require_fire();
  fix.fire_parameters.alpha_start = number(value, "a number in (0, 1)", is_in_unit_interval);
}

// delay N: FIRE's steps with P > 0 before the time step grows
void FixRelaxQuasistatic::KeywordParser::parse_delay(const std::string &value)
{
  require_fire();
  long delay = -1;
  if (utils::is_integer(value)) {
    errno = 0;    // a value beyond a long is refused like a negative one, not thrown past LAMMPS
    delay = std::strtol(value.c_str(), nullptr, 10);
    if (errno == ERANGE) delay = -1;
  }
  if (delay < 0) refuse(value, "an integer >= 0");
  fix.fire_parameters.delay = delay;
}

// what only the whole line can tell
void FixRelaxQuasistatic::KeywordParser::check_settings() const
{
  if (fix.scheme == isopack::RelaxScheme::drag && fix.contact_variable.empty() && fix.contact_time == 0.0)
    error->all(FLERR, "fix relax/quasistatic: drag needs the binary contact duration, its unit of time: "
                      "add 'contact t_c' (a time > 0) or 'contact v_name'");
  const std::string problem = isopack::fire_parameters_problem(fix.fire_parameters);
  if (!problem.empty()) error->all(FLERR, "fix relax/quasistatic: {}", problem);
}

FixRelaxQuasistatic::FixRelaxQuasistatic(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), scheme(isopack::RelaxScheme::paper), strength(0.0), fire_running(false),
    contact_time(0.0), contact_index(-1), gate_index(-1), start_dt(0.0), last_gate(1.0), applied_steps(0), fire_stops(0)
{
  KeywordParser(*this, narg, arg).parse();

  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix relax/quasistatic needs finite-size spheres with radius, mass, omega and torque "
                      "(atom_style sphere)");

  vector_flag = 1;
  size_vector = VECTOR_SIZE;
  global_freq = 1;
  extvector = 0;
  dynamic_group_allow = 0;
}
