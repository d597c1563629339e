/* ----------------------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md): its keywords (the constructor),
   the targets and imax as numbers or equal-style variables.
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
#include "modify.h"
#include "pair.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

FixPressQuasistatic::FixPressQuasistatic(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), release_spin(true), pressure(nullptr), list(nullptr), hertz_mindlin(nullptr), mean_diameter(0.0),
    mean_mass(0.0), grain_count(0), coordination(0.0), solid_fraction(0.0), rotational_energy_ratio(0.0),
    spin_releases(0), network_losses(0)
{
  const std::string usage = "fix press/quasistatic: expected 'fix ID group press/quasistatic "
                            "iso P | x Px y Py z Pz [imax I] [relax c] [response c] [tolerance force eF stress eS energy eE] "
                            "[spin release|keep]'";
  imax.value = cell.imax;
  bool given[3] = {false, false, false};
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    auto need = [&](int n) {
      if (iarg + n >= narg) error->all(FLERR, "fix press/quasistatic: keyword '{}' needs {} value(s); {}", key, n, usage);
    };
    // a target given twice (iso and x, or x twice) would silently override the first
    auto give = [&](int k) {
      if (given[k])
        error->all(FLERR, "fix press/quasistatic: the target stress along {} is given twice ('{}' after 'iso' or '{}'); "
                          "give either 'iso P' or all of 'x Px y Py z Pz'", AXIS_NAME[k], key, AXIS_NAME[k]);
      given[k] = true;
    };
    if (key == "iso") {
      need(1);
      for (int k = 0; k < 3; k++) {
        give(k);
        parse_setting(targets[k], arg[iarg + 1], "iso");
      }
      iarg += 2;
    } else if (key == "x" || key == "y" || key == "z") {
      need(1);
      const int k = key[0] - 'x';
      give(k);
      parse_setting(targets[k], arg[iarg + 1], arg[iarg]);
      iarg += 2;
    } else if (key == "imax") {
      need(1);
      parse_setting(imax, arg[iarg + 1], "imax");
      if (imax.variable.empty() && imax.value <= 0.0)
        error->all(FLERR, "fix press/quasistatic: imax must be > 0, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "relax") {
      need(1);
      cell.relaxation = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (cell.relaxation <= 0.0)
        error->all(FLERR, "fix press/quasistatic: relax must be a number > 0, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "response") {
      need(1);
      cell.response = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (cell.response <= 0.0)
        error->all(FLERR, "fix press/quasistatic: response must be a number > 0, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "spin") {
      need(1);
      const std::string value = arg[iarg + 1];
      if (value != "release" && value != "keep")
        error->all(FLERR, "fix press/quasistatic: spin expects 'release' or 'keep', got '{}'", value);
      release_spin = value == "release";
      iarg += 2;
    } else if (key == "tolerance") {
      iarg++;
      int read = 0;
      while (iarg < narg) {
        const std::string which = arg[iarg];
        double *slot = which == "force" ? &tolerances.force
            : which == "stress"         ? &tolerances.stress
            : which == "energy"         ? &tolerances.energy
                                        : nullptr;
        if (!slot) break;
        if (iarg + 1 >= narg)
          error->all(FLERR, "fix press/quasistatic: tolerance {} needs a value (a number > 0); {}", which, usage);
        *slot = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (*slot <= 0.0)
          error->all(FLERR, "fix press/quasistatic: tolerance {} must be > 0, got {}", which, arg[iarg + 1]);
        iarg += 2;
        read++;
      }
      if (read == 0)
        error->all(FLERR, "fix press/quasistatic: tolerance expects one or more of 'force eF', "
                          "'stress eS', 'energy eE'");
    } else {
      error->all(FLERR, "fix press/quasistatic: unknown keyword '{}'; {}", key, usage);
    }
  }
  for (int k = 0; k < 3; k++)
    if (!given[k])
      error->all(FLERR, "fix press/quasistatic: no target stress along {}: give 'iso P' or all of 'x Px y Py z Pz'",
                 AXIS_NAME[k]);

  check_box();
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix press/quasistatic needs finite-size spheres with radius, omega and torque "
                      "(atom_style sphere)");

  // x, y and z: LAMMPS's Domain::init() then refuses a second fix that changes any of them ("Must not
  // have multiple fixes change box parameter x"); one that changes only the tilts needs a triclinic
  // box, which check_box() refuses
  box_change |= BOX_CHANGE_SIZE;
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
        control_stiffness[k] = 0.0;
  control_step = -1;
  for (int k = 0; k < 3; k++) target_now[k] = targets[k].value;

  id_press = std::string(id) + "_press";
  modify->add_compute(id_press + " all pressure NULL virial");
}

FixPressQuasistatic::~FixPressQuasistatic()
{
  if (modify) modify->delete_compute(id_press);
  // the box no longer moves: the pair style must stop adding the affine velocity
  if (domain)
    for (int k = 0; k < 3; k++) domain->h_rate[k] = domain->h_ratelo[k] = 0.0;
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
  return value;
}
