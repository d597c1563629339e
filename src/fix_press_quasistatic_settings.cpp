// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md): its keywords (the constructor,
   through KeywordParser: a table of keywords, a small function each), the targets and imax as
   numbers or equal-style variables.
------------------------------------------------------------------------- */

#include "fix_press_quasistatic.h"

#include "press_quasistatic_outputs.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "irregular.h"
#include "modify.h"
#include "pair.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const char USAGE[] = "fix press/quasistatic: expected 'fix ID group press/quasistatic "
                     "iso P | x C y C z C (C: P, stress P, rate I or fixed) [yz|xz|xy rate I] [pref P] [imax I] "
                     "[relax c] [response c] [integral c] [tolerance force eF stress eS energy eE] [spin release|keep] "
                     "[origin restart|here] [flip yes|no] [integrate yes|no]'";
}    // namespace

// The constructor's words after the style name, read keyword by keyword into the fix's settings.
// A nested class, so that it may set the fix's private settings while the fix's header only declares it.
class FixPressQuasistatic::KeywordParser {
 public:
  KeywordParser(FixPressQuasistatic &fix, int narg, char **arg) : fix(fix), error(fix.error), narg(narg), arg(arg) {}
  void parse();

 private:
  FixPressQuasistatic &fix;
  Error *error;
  const int narg;
  char **const arg;
  int iarg = 3;                             // the keyword being read
  bool given[3] = {false, false, false};    // the axes whose target stress is set

  const char *value_of_keyword() const;
  void give_target(int axis);
  void parse_iso();
  void parse_axis();
  void parse_tilt();
  void parse_reference();
  void parse_origin();
  void parse_switch();
  void parse_imax();
  void parse_cell_constant();
  void parse_integral();
  void parse_spin();
  bool two_way_choice(const char *first, const char *second);
  void parse_tolerance();
  bool parse_tolerance_entry();
  void check_every_target_given() const;
  void check_reference() const;
};

void FixPressQuasistatic::KeywordParser::parse()
{
  using Parse = void (KeywordParser::*)();
  static const std::pair<const char *, Parse> KEYWORDS[] = {
      {"iso", &KeywordParser::parse_iso},
      {"x", &KeywordParser::parse_axis},
      {"y", &KeywordParser::parse_axis},
      {"z", &KeywordParser::parse_axis},
      {"yz", &KeywordParser::parse_tilt},
      {"xz", &KeywordParser::parse_tilt},
      {"xy", &KeywordParser::parse_tilt},
      {"pref", &KeywordParser::parse_reference},
      {"origin", &KeywordParser::parse_origin},
      {"flip", &KeywordParser::parse_switch},
      {"integrate", &KeywordParser::parse_switch},
      {"imax", &KeywordParser::parse_imax},
      {"relax", &KeywordParser::parse_cell_constant},
      {"response", &KeywordParser::parse_cell_constant},
      {"integral", &KeywordParser::parse_integral},
      {"spin", &KeywordParser::parse_spin},
      {"tolerance", &KeywordParser::parse_tolerance},
  };
  while (iarg < narg) {
    const char *key = arg[iarg];
    const auto *known = std::find_if(std::begin(KEYWORDS), std::end(KEYWORDS),
                                     [key](const auto &keyword) { return strcmp(keyword.first, key) == 0; });
    if (known == std::end(KEYWORDS)) error->all(FLERR, "fix press/quasistatic: unknown keyword '{}'; {}", key, USAGE);
    (this->*known->second)();
  }
  check_every_target_given();
  check_reference();
  // after every keyword: response may come after integral
  if (fix.cell.integral > 0.0 && fix.cell.integral <= fix.cell.response)
    error->all(FLERR, "fix press/quasistatic: integral must be 0 (off) or a number > response ({}, the limit of "
                      "stability), got {}", fix.cell.response, fix.cell.integral);
}

// The one value after the keyword being read.
const char *FixPressQuasistatic::KeywordParser::value_of_keyword() const
{
  if (iarg + 1 >= narg)
    error->all(FLERR, "fix press/quasistatic: keyword '{}' needs 1 value(s); {}", arg[iarg], USAGE);
  return arg[iarg + 1];
}

// A target given twice (iso and x, or x twice) would silently override the first.
void FixPressQuasistatic::KeywordParser::give_target(int axis)
{
  if (given[axis])
    error->all(FLERR, "fix press/quasistatic: the target stress along {} is given twice ('{}' after 'iso' or '{}'); "
                      "give either 'iso P' or all of 'x Px y Py z Pz'", AXIS_NAME[axis], arg[iarg], AXIS_NAME[axis]);
  given[axis] = true;
}

// iso P
void FixPressQuasistatic::KeywordParser::parse_iso()
{
  const char *value = value_of_keyword();
  for (int axis = 0; axis < 3; axis++) {
    give_target(axis);
    fix.parse_setting(fix.targets[axis], value, "iso");
  }
  iarg += 2;
}

// x P, x stress P, x rate I or x fixed (and y, z)
void FixPressQuasistatic::KeywordParser::parse_axis()
{
  const char *value = value_of_keyword();
  const char *axis_name = arg[iarg];
  const int axis = axis_name[0] - 'x';
  give_target(axis);
  const std::string mode = value;
  if (mode == "fixed") {
    fix.control[axis] = isopack::AxisControl::fixed;
    iarg += 2;
    return;
  }
  if (mode == "stress" || mode == "rate") {
    if (iarg + 2 >= narg)
      error->all(FLERR, "fix press/quasistatic: '{} {}' needs a value ({}); {}", axis_name, mode,
                 mode == "stress" ? "a stress > 0 or v_name" : "a signed inertia number or v_name", USAGE);
    if (mode == "stress") {
      fix.parse_setting(fix.targets[axis], arg[iarg + 2], axis_name);
    } else {
      fix.control[axis] = isopack::AxisControl::rate;
      fix.parse_signed_setting(fix.axis_inertia[axis], arg[iarg + 2], axis_name);
    }
    iarg += 3;
    return;
  }
  fix.parse_setting(fix.targets[axis], value, axis_name);
  iarg += 2;
}

// yz rate I, xz rate I or xy rate I: a tilt moved at an imposed shear rate; a tilt not given is held.
void FixPressQuasistatic::KeywordParser::parse_tilt()
{
  const std::string name = arg[iarg];
  const int tilt = name == "yz" ? isopack::YZ : name == "xz" ? isopack::XZ : isopack::XY;
  const std::string mode = value_of_keyword();
  if (mode == "fixed")
    error->all(FLERR, "fix press/quasistatic: '{} fixed' is not a setting: a tilt that is not given is held fixed; "
                      "give '{} rate I' to shear the cell, or nothing", name, name);
  if (mode != "rate")
    error->all(FLERR, "fix press/quasistatic: {} expects 'rate I' (a signed inertia number or v_name), got '{}'; {}",
               name, mode, USAGE);
  if (fix.sheared[tilt]) error->all(FLERR, "fix press/quasistatic: the shear rate {} is given twice", name);
  if (iarg + 2 >= narg)
    error->all(FLERR, "fix press/quasistatic: '{} rate' needs a value (a signed inertia number or v_name); {}", name,
               USAGE);
  fix.sheared[tilt] = true;
  fix.parse_signed_setting(fix.shear_inertia[tilt], arg[iarg + 2], name.c_str());
  iarg += 3;
}

// pref P: the pressure unit of the rates and of the equilibrium test when no axis is stress-controlled
void FixPressQuasistatic::KeywordParser::parse_reference()
{
  fix.parse_setting(fix.reference, value_of_keyword(), "pref");
  fix.reference_given = true;
  iarg += 2;
}

// Keyword `first|second`: true for `first`, an error naming both for anything else.
bool FixPressQuasistatic::KeywordParser::two_way_choice(const char *first, const char *second)
{
  const std::string value = value_of_keyword();
  if (value != first && value != second)
    error->all(FLERR, "fix press/quasistatic: {} expects '{}' or '{}', got '{}'", arg[iarg], first, second, value);
  iarg += 2;
  return value == first;
}

// origin here|restart
void FixPressQuasistatic::KeywordParser::parse_origin()
{
  fix.origin_here = two_way_choice("here", "restart");
}

// flip yes|no, integrate yes|no
void FixPressQuasistatic::KeywordParser::parse_switch()
{
  bool &setting = strcmp(arg[iarg], "flip") == 0 ? fix.flip_enabled : fix.integrate;
  setting = two_way_choice("yes", "no");
}

// imax I
void FixPressQuasistatic::KeywordParser::parse_imax()
{
  const char *value = value_of_keyword();
  fix.parse_setting(fix.imax, value, "imax");
  if (fix.imax.variable.empty() && fix.imax.value <= 0.0)
    error->all(FLERR, "fix press/quasistatic: imax must be > 0, got {}", value);
  iarg += 2;
}

// relax c or response c: constants of the cell law (cell_controller.h)
void FixPressQuasistatic::KeywordParser::parse_cell_constant()
{
  const char *value = value_of_keyword();
  const std::string key = arg[iarg];
  double &constant = key == "relax" ? fix.cell.relaxation : fix.cell.response;
  constant = utils::numeric(FLERR, value, false, fix.lmp);
  if (constant <= 0.0) error->all(FLERR, "fix press/quasistatic: {} must be a number > 0, got {}", key, value);
  iarg += 2;
}

// integral c_i: the integral time of the stress error in grain-scale units; 0 turns it off
void FixPressQuasistatic::KeywordParser::parse_integral()
{
  const char *value = value_of_keyword();
  fix.cell.integral = utils::numeric(FLERR, value, false, fix.lmp);
  if (!(fix.cell.integral >= 0.0))
    error->all(FLERR, "fix press/quasistatic: integral must be 0 (off) or a number > response, got {}", value);
  fix.integral_given = true;
  iarg += 2;
}

// spin release|keep
void FixPressQuasistatic::KeywordParser::parse_spin()
{
  fix.release_spin = two_way_choice("release", "keep");
}

// tolerance followed by one or more of force eF, stress eS, energy eE
void FixPressQuasistatic::KeywordParser::parse_tolerance()
{
  iarg++;
  int read = 0;
  while (iarg < narg && parse_tolerance_entry()) read++;
  if (read == 0)
    error->all(FLERR, "fix press/quasistatic: tolerance expects one or more of 'force eF', "
                      "'stress eS', 'energy eE'");
}

// One "force eF", "stress eS" or "energy eE" at iarg; false, reading nothing, if iarg holds another word.
bool FixPressQuasistatic::KeywordParser::parse_tolerance_entry()
{
  const std::string which = arg[iarg];
  double *tolerance = which == "force" ? &fix.tolerances.force
      : which == "stress"              ? &fix.tolerances.stress
      : which == "energy"              ? &fix.tolerances.energy
                                       : nullptr;
  if (!tolerance) return false;
  if (iarg + 1 >= narg)
    error->all(FLERR, "fix press/quasistatic: tolerance {} needs a value (a number > 0); {}", which, USAGE);
  *tolerance = utils::numeric(FLERR, arg[iarg + 1], false, fix.lmp);
  if (*tolerance <= 0.0)
    error->all(FLERR, "fix press/quasistatic: tolerance {} must be > 0, got {}", which, arg[iarg + 1]);
  iarg += 2;
  return true;
}

void FixPressQuasistatic::KeywordParser::check_every_target_given() const
{
  for (int axis = 0; axis < 3; axis++)
    if (!given[axis])
      error->all(FLERR, "fix press/quasistatic: no control along {}: give 'iso P' or all of x, y and z, each as "
                        "'P', 'stress P', 'rate I' or 'fixed'", AXIS_NAME[axis]);
}

// P_ref is the mean stress-controlled target; pref is needed, and only allowed, when there is none.
void FixPressQuasistatic::KeywordParser::check_reference() const
{
  bool any_stress = false;
  for (const auto mode : fix.control) any_stress = any_stress || mode == isopack::AxisControl::stress;
  if (!any_stress && !fix.reference_given)
    error->all(FLERR, "fix press/quasistatic: no axis is stress-controlled, so the pressure unit of the rates and of "
                      "the equilibrium test is not defined: give 'pref P' (a stress > 0 or v_name)");
  if (any_stress && fix.reference_given)
    error->all(FLERR, "fix press/quasistatic: 'pref' contradicts the stress-controlled axes, whose mean target is "
                      "P_ref; give 'pref' only when every axis is 'rate' or 'fixed'");
}

FixPressQuasistatic::FixPressQuasistatic(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), reference_given(false), origin_here(false), flip_enabled(true), integral_given(false),
    release_spin(true), integrate(false), fused_remap(false), fused_sums(false),
    pressure(nullptr), list(nullptr), hertz_mindlin(nullptr), irregular(nullptr), mean_diameter(0.0),
    mean_mass(0.0), grain_count(0), coordination(0.0), solid_fraction(0.0), rotational_energy_ratio(0.0),
    spin_releases(0), network_losses(0)
{
  imax.value = cell.imax;    // the cell law's default unless the deck gives imax
  for (int k = 0; k < 3; k++) {
    control[k] = isopack::AxisControl::stress;
    sheared[k] = false;
  }
  KeywordParser(*this, narg, arg).parse();
  // a side that must keep moving while the cell is strained holds its stress by integral action; a
  // cell that comes to rest does not need it (its equilibrium must be that of a cell at rest)
  if (!integral_given) cell.integral = driven() ? DRIVEN_INTEGRAL : 0.0;

  check_box();
  check_controls();
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix press/quasistatic needs finite-size spheres with radius, omega and torque "
                      "(atom_style sphere)");
  check_integration_style();

  // x, y and z: LAMMPS's Domain::init() then refuses a second fix that changes any of them ("Must not
  // have multiple fixes change box parameter x"); one that changes only the tilts needs a triclinic
  // box, which check_box() refuses
  box_change |= BOX_CHANGE_SIZE;
  if (any_sheared()) {
    box_change |= BOX_CHANGE_SHAPE;
    // a flip remaps the atoms into the new cell, which needs a new neighbour list
    if (flip_enabled) {
      force_reneighbor = 1;
      // atoms migrate in pre_exchange: LAMMPS then checks that the contact history's fix comes first,
      // so that the history it packs there travels with them
      pre_exchange_migrate = 1;
      irregular = new Irregular(lmp);
    }
    next_reneighbor = -1;
  }
  no_change_box = 1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = VECTOR_SIZE;
  static_assert(VECTOR_SIZE == isopack::press_output::COUNT, "one name per output (press_quasistatic_outputs.h)");
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  restart_global = 1;
  nevery = 1;

  for (int k = 0; k < 3; k++)
    stress[k] = contact_stress[k] = stiffness[k] = strain_rate[k] = box_rate[k] = control_stress[k] =
        control_stiffness[k] = shear_stress[k] = shear_rate[k] = shear_strain[k] = tilt_rate[k] = error_integral[k] =
            0.0;
  control_step = -1;
  flips = 0;
  for (int k = 0; k < 3; k++) {
    target_now[k] = targets[k].value;
    reference_length[k] = domain->prd[k];
  }
  reference_now = reference.value;

  id_press = std::string(id) + "_press";
  modify->add_compute(id_press + " all pressure NULL virial");
}

FixPressQuasistatic::~FixPressQuasistatic()
{
  delete irregular;
  if (modify) modify->delete_compute(id_press);
  // the box no longer moves: the pair style must stop adding the affine velocity
  if (domain) {
    for (double &rate : domain->h_rate) rate = 0.0;
    for (double &rate : domain->h_ratelo) rate = 0.0;
  }
}

void FixPressQuasistatic::parse_setting(Setting &setting, const char *arg, const char *keyword)
{
  if (utils::strmatch(arg, "^v_")) {
    setting.variable = arg + 2;
    return;
  }
  setting.variable.clear();
  setting.value = utils::numeric(FLERR, arg, false, lmp);
  if (setting.value <= 0.0)
    error->all(FLERR, "fix press/quasistatic: {} expects a number > 0 or v_name, got {}", keyword, arg);
}

// A signed inertia number: any finite number, or v_name (checked finite at every step).
void FixPressQuasistatic::parse_signed_setting(Setting &setting, const char *arg, const char *keyword)
{
  if (utils::strmatch(arg, "^v_")) {
    setting.variable = arg + 2;
    return;
  }
  setting.variable.clear();
  if (!utils::is_double(arg))
    error->all(FLERR, "fix press/quasistatic: {} rate expects a finite signed inertia number or v_name, got {}", keyword,
               arg);
  setting.value = utils::numeric(FLERR, arg, false, lmp);
  if (!std::isfinite(setting.value))
    error->all(FLERR, "fix press/quasistatic: {} rate expects a finite signed inertia number or v_name, got {}", keyword,
               arg);
}

void FixPressQuasistatic::bind_variable(Setting &setting, const char *keyword)
{
  if (setting.variable.empty()) return;
  setting.index = input->variable->find(setting.variable.c_str());
  if (setting.index < 0)
    error->all(FLERR, "fix press/quasistatic: variable '{}' given for {} does not exist", setting.variable, keyword);
  if (!input->variable->equalstyle(setting.index))
    error->all(FLERR, "fix press/quasistatic: variable '{}' given for {} must be equal-style", setting.variable,
               keyword);
}

// An equal-style variable has the same value on every rank, so every rank takes this error together.
double FixPressQuasistatic::current(const Setting &setting, const char *keyword, bool positive)
{
  if (setting.variable.empty()) return setting.value;
  const double value = input->variable->compute_equal(setting.index);
  if (positive && !(value > 0.0 && std::isfinite(value)))
    error->all(FLERR, "fix press/quasistatic: {} from variable '{}' is {} at step {}; it must be a finite number > 0",
               keyword, setting.variable, value, update->ntimestep);
  if (!std::isfinite(value))
    error->all(FLERR, "fix press/quasistatic: {} from variable '{}' is {} at step {}; it must be a finite number",
               keyword, setting.variable, value, update->ntimestep);
  return value;
}
