/* ----------------------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md)
------------------------------------------------------------------------- */

#include "fix_press_quasistatic.h"

#include "press_quasistatic_outputs.h"
#include "pair_gran_hertz_mindlin.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "math_const.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

constexpr double SPHERE_INERTIA = 0.4;    // I = 0.4 m r^2

const char *const AXIS_NAME[3] = {"x", "y", "z"};

// What is not finite on one grain, as bits of NONFINITE_NAME.
const char *const NONFINITE_NAME[5] = {"position", "velocity", "spin", "force", "torque"};
int nonfinite_kinds(const double *x, const double *v, const double *omega, const double *f, const double *torque)
{
  const double *values[5] = {x, v, omega, f, torque};
  int kinds = 0;
  for (int q = 0; q < 5; q++)
    if (!std::isfinite(values[q][0]) || !std::isfinite(values[q][1]) || !std::isfinite(values[q][2])) kinds |= 1 << q;
  return kinds;
}

std::string join_tags(const std::vector<tagint> &tags)
{
  std::string text;
  for (const tagint tag : tags) text += (text.empty() ? "" : " ") + std::to_string(tag);
  return text;
}

}    // namespace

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

int FixPressQuasistatic::setmask()
{
  return POST_INTEGRATE | END_OF_STEP;
}

void FixPressQuasistatic::check_box()
{
  if (domain->dimension != 3)
    error->all(FLERR, "fix press/quasistatic needs a 3d simulation (dimension 3): it controls the three cell lengths");
  if (domain->triclinic) error->all(FLERR, "fix press/quasistatic needs an orthogonal box, not a triclinic one");
  if (!domain->xperiodic || !domain->yperiodic || !domain->zperiodic)
    error->all(FLERR, "fix press/quasistatic needs a box periodic in x, y and z (boundary p p p)");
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

void FixPressQuasistatic::update_targets()
{
  for (int k = 0; k < 3; k++) target_now[k] = current(targets[k], AXIS_NAME[k], true);
  cell.imax = current(imax, "imax", true);
}

double FixPressQuasistatic::mean_target() const
{
  return (target_now[0] + target_now[1] + target_now[2]) / 3.0;
}

void FixPressQuasistatic::init()
{
  check_box();
  if (!force->pair)
    error->all(FLERR, "fix press/quasistatic needs a pair style for the contacts (e.g. pair_style gran/hertz/mindlin)");
  for (int k = 0; k < 3; k++) bind_variable(targets[k], AXIS_NAME[k]);
  bind_variable(imax, "imax");

  pressure = modify->get_compute_by_id(id_press);
  if (!pressure) error->all(FLERR, "fix press/quasistatic: its pressure compute {} is missing", id_press);

  hertz_mindlin = dynamic_cast<PairGranHertzMindlin *>(force->pair_match("gran/hertz/mindlin", 1));
  if (hertz_mindlin) hertz_mindlin->request_stiffness_sums();
  // also with gran/hertz/mindlin: the fallback when its sums are not those of this step
  neighbor->add_request(this, NeighConst::REQ_SIZE);
}

void FixPressQuasistatic::init_list(int, NeighList *ptr)
{
  list = ptr;
}

void FixPressQuasistatic::setup(int)
{
  double local[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) {
      local[0] += 2.0 * atom->radius[i];
      local[1] += atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
      local[2] += 1.0;
    }
  double total[3];
  MPI_Allreduce(local, total, 3, MPI_DOUBLE, MPI_SUM, world);
  if (total[2] == 0.0) error->all(FLERR, "fix press/quasistatic: group {} has no atoms", group->names[igroup]);
  grain_count = static_cast<bigint>(total[2]);
  mean_diameter = total[0] / total[2];
  mean_mass = total[1] / total[2];

  publish_box_rate();    // a restarted run uses the rate of the step written
  measure();
  check_time_step();
  // The set-up force evaluation uses full-step velocities where the step itself used half-step
  // ones, so its viscous forces differ: the cell keeps the stress of the end of that step when it
  // has one (a continued or restarted run), and stays on the trajectory of a continuous run.
  if (control_step != update->ntimestep) keep_for_control();
}

/* ----------------------------------------------------------------------
   cell step before the force evaluation (like fix nh), so that split runs equal continuous ones:
   the rate comes from the stress measured at the end of the previous step
------------------------------------------------------------------------- */

void FixPressQuasistatic::post_integrate()
{
  update_targets();
  const double nktv2p = force->nktv2p;
  const double mass = mean_mass / force->ftm2v;    // so that F = m a holds in these units
  const double pressure_now = mean_target() / nktv2p;
  double new_length[3];
  for (int k = 0; k < 3; k++) {
    strain_rate[k] = isopack::controlled_strain_rate(strain_rate[k], control_stress[k] / nktv2p, target_now[k] / nktv2p,
                                                     control_stiffness[k] / nktv2p, pressure_now, mean_diameter, mass,
                                                     update->dt, cell);
    new_length[k] = isopack::advance_length(domain->prd[k], strain_rate[k], update->dt);
  }
  remap_cell(new_length);
}

void FixPressQuasistatic::remap_cell(const double new_length[3])
{
  const int nlocal = atom->nlocal;
  domain->x2lamda(nlocal);
  for (int k = 0; k < 3; k++) {
    const double centre = 0.5 * (domain->boxlo[k] + domain->boxhi[k]);
    const double old_length = domain->prd[k];
    domain->boxlo[k] = centre - 0.5 * new_length[k];
    domain->boxhi[k] = centre + 0.5 * new_length[k];
    box_rate[k] = (new_length[k] - old_length) / update->dt;    // LAMMPS: rate of the box lengths
  }
  domain->set_global_box();
  domain->set_local_box();
  domain->lamda2x(nlocal);
  publish_box_rate();
}

void FixPressQuasistatic::publish_box_rate()
{
  for (int k = 0; k < 3; k++) {
    domain->h_rate[k] = box_rate[k];
    domain->h_ratelo[k] = -0.5 * box_rate[k];
  }
}

void FixPressQuasistatic::end_of_step()
{
  measure();
  keep_for_control();
}

void FixPressQuasistatic::keep_for_control()
{
  for (int k = 0; k < 3; k++) {
    control_stress[k] = stress[k];
    control_stiffness[k] = stiffness[k];
  }
  control_step = update->ntimestep;
}

/* ----------------------------------------------------------------------
   everything the outputs and the next cell step need, reduced over all ranks
------------------------------------------------------------------------- */

void FixPressQuasistatic::measure()
{
  update_targets();
  measure_stress();
  measure_contacts();
  measure_solid_fraction();

  double translational_energy = 0.0, rotational_energy = 0.0;
  isopack::PackingMeasurement grains = measure_grains(translational_energy, rotational_energy);
  check_finite();
  report = isopack::assess_equilibrium(grains, tolerances);
  const double energy_unit = mean_target() / force->nktv2p * std::pow(mean_diameter, 3);
  if (release_spin &&
      isopack::release_free_spin(report, translational_energy / grain_count / energy_unit, tolerances)) {
    const double released = release_spin_of_group();
    grains.kinetic_energy_per_grain -= released / grain_count;
    rotational_energy -= released;
    report = isopack::assess_equilibrium(grains, tolerances);
    spin_releases++;
  }
  rotational_energy_ratio = rotational_energy / grain_count / energy_unit;

  const bool extending = strain_rate[0] + strain_rate[1] + strain_rate[2] > 0.0;
  const bool lost = network.update(coordination, extending);
  if (lost) network_losses++;
  if (lost && comm->me == 0)
    error->warning(FLERR, "fix press/quasistatic: the contact network broke during a decompression at step {} "
                          "(coordination number {:.3g}, target pressure {}): the packing is a gas, the protocol "
                          "is no longer quasistatic",
                   update->ntimestep, coordination, mean_target());

  pressure->addstep(update->ntimestep + 1);
}

/* ----------------------------------------------------------------------
   A non-finite force, position, velocity, stress or cell size is an error at the step it appears,
   never a measurement: NaN compares false with every tolerance, and max() would read it as 0.
   Every rank has the reduced counts, so every rank stops together.
------------------------------------------------------------------------- */

void FixPressQuasistatic::check_finite()
{
  if (nonfinite_grains > 0) {
    // the first few IDs of every rank, to name them
    const int nprocs = comm->nprocs;
    std::vector<tagint> mine(NAMED_GRAINS, 0), all(NAMED_GRAINS * nprocs, 0);
    std::copy(local_nonfinite.begin(), local_nonfinite.end(), mine.begin());
    MPI_Allgather(mine.data(), NAMED_GRAINS, MPI_LMP_TAGINT, all.data(), NAMED_GRAINS, MPI_LMP_TAGINT, world);
    std::vector<tagint> named;
    for (const tagint tag : all)
      if (tag > 0) named.push_back(tag);
    std::sort(named.begin(), named.end());
    if (named.size() > NAMED_GRAINS) named.resize(NAMED_GRAINS);
    std::string kinds;
    for (int q = 0; q < 5; q++)
      if (nonfinite_kinds_all & (1 << q)) kinds += (kinds.empty() ? "" : ", ") + std::string(NONFINITE_NAME[q]);
    error->all(FLERR, "fix press/quasistatic: non-finite {} at step {} on {} grain(s), IDs {}{}: the run blew up "
                      "or started from a broken state (coincident grains, a NaN in the data or restart file, a time "
                      "step too large for the contacts)",
               kinds, update->ntimestep, nonfinite_grains, join_tags(named),
               nonfinite_grains > static_cast<bigint>(named.size()) ? " ..." : "");
  }
  for (int k = 0; k < 3; k++)
    if (!std::isfinite(stress[k]))
      error->all(FLERR, "fix press/quasistatic: non-finite stress at step {}: sigma = {} {} {} (the grains' forces and "
                        "velocities are finite: another pair style or fix contributes a non-finite virial)",
                 update->ntimestep, stress[0], stress[1], stress[2]);
  for (int k = 0; k < 3; k++)
    if (!std::isfinite(domain->prd[k]) || !(domain->prd[k] > 0.0))
      error->all(FLERR, "fix press/quasistatic: the cell length along {} is {} at step {}; it must be finite and > 0",
                 AXIS_NAME[k], domain->prd[k], update->ntimestep);
}

/* ----------------------------------------------------------------------
   At set-up, with gran/hertz/mindlin: the time step against the contacts. Two limits, both
   errors (a run beyond them blows up, and would end in "Lost atoms"):
   - the duration of a binary contact at the imposed pressure, 1.2 kappa^-1/2 tau (doc/model.md
     section 4): dt at most half of it (the decks' dtfrac is in (0, 0.5]);
   - the stiffest contact present: the explicit step of a damped oscillator of frequency
     omega = sqrt(K_N/m*) is stable only for dt < 2 (sqrt(1 + zeta^2) - zeta) / omega.
------------------------------------------------------------------------- */

void FixPressQuasistatic::check_time_step()
{
  if (!hertz_mindlin) return;
  const double dt = update->dt;
  const double pressure_now = mean_target() / force->nktv2p;
  const double mass = mean_mass / force->ftm2v;
  const double plane_modulus =
      hertz_mindlin->youngs_modulus(1) / (1.0 - hertz_mindlin->poisson_ratio(1) * hertz_mindlin->poisson_ratio(1));
  const double contact_duration = 1.2 * std::sqrt(mass / (mean_diameter * pressure_now)) *
      std::pow(pressure_now / plane_modulus, 1.0 / 3.0);
  if (dt > 0.5 * contact_duration)
    error->all(FLERR, "fix press/quasistatic: the time step {:.4g} is {:.3g} times the duration of a binary contact at "
                      "the imposed pressure {:.4g} (1.2 kappa^-1/2 tau = {:.4g}, doc/study.md); it must be at most "
                      "0.5 times it (the decks use dtfrac = 0.05)",
               dt, dt / contact_duration, mean_target(), contact_duration);

  // the stiffest contact: largest omega dt over its limit, and its grains
  double worst = 0.0, worst_overlap = 0.0, worst_zeta = 0.0;
  tagint worst_tags[2] = {0, 0};
  double **x = atom->x;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      const double delta[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double distance = std::sqrt(delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2]);
      const double radius_sum = radius[i] + radius[j];
      if (distance >= radius_sum || !rmass) continue;
      const isopack::ContactCoefficients &c = hertz_mindlin->coefficients(type[i], type[j]);
      const double stiffness = isopack::hertz_stiffness(c.effective_modulus, radius[i] * radius[j] / radius_sum,
                                                        radius_sum - distance);
      const double reduced_mass = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);
      const double limit = 2.0 * (std::sqrt(1.0 + c.damping_ratio * c.damping_ratio) - c.damping_ratio) /
          std::sqrt(stiffness / reduced_mass);
      if (dt / limit > worst) {
        worst = dt / limit;
        worst_overlap = (radius_sum - distance) / radius_sum;
        worst_zeta = c.damping_ratio;
        worst_tags[0] = atom->tag[i];
        worst_tags[1] = atom->tag[j];
      }
    }
  }
  struct {
    double value;
    int rank;
  } mine = {worst, comm->me}, largest;
  MPI_Allreduce(&mine, &largest, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (largest.value <= 1.0) return;
  double details[2] = {worst_overlap, worst_zeta};
  MPI_Bcast(details, 2, MPI_DOUBLE, largest.rank, world);
  MPI_Bcast(worst_tags, 2, MPI_LMP_TAGINT, largest.rank, world);
  error->all(FLERR, "fix press/quasistatic: the time step {:.4g} is {:.3g} times the stability limit of the stiffest "
                    "contact at set-up (grains {} and {}, overlap {:.3g} of their mean diameter, zeta {}): the run would "
                    "blow up; lower the time step (dtfrac), the damping zeta, or the overlaps of the start state",
             dt, largest.value, worst_tags[0], worst_tags[1], details[0], details[1]);
}

// eq. (5): contact virial from LAMMPS's pressure compute plus the kinetic term of the stored
// velocities, which are the fluctuations since positions follow the cell affinely.
void FixPressQuasistatic::measure_stress()
{
  pressure->compute_vector();
  double local[3] = {0.0, 0.0, 0.0};
  double **v = atom->v;
  for (int i = 0; i < atom->nlocal; i++) {
    const double mass = atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
    for (int k = 0; k < 3; k++) local[k] += mass * v[i][k] * v[i][k];
  }
  double kinetic[3];
  MPI_Allreduce(local, kinetic, 3, MPI_DOUBLE, MPI_SUM, world);
  const double volume = domain->xprd * domain->yprd * domain->zprd;
  for (int k = 0; k < 3; k++) {
    contact_stress[k] = pressure->vector[k];
    stress[k] = contact_stress[k] + kinetic[k] * force->mvv2e * force->nktv2p / volume;
  }
}

// Affine stiffness of the contact network (cell_controller.h) from the overlapping pairs: summed by
// gran/hertz/mindlin in its force evaluation of this step, else by a loop over the fix's own list.
void FixPressQuasistatic::measure_contacts()
{
  const isopack::AffineStiffnessSums *from_pair =
      hertz_mindlin ? hertz_mindlin->stiffness_sums_of_step(update->ntimestep) : nullptr;
  const isopack::AffineStiffnessSums sums = from_pair ? *from_pair : sum_contacts();
  const double local[5] = {sums.stiffness_weight[0], sums.stiffness_weight[1], sums.stiffness_weight[2],
                           sums.virial_weight, sums.contacts};
  double total[5];
  MPI_Allreduce(local, total, 5, MPI_DOUBLE, MPI_SUM, world);
  isopack::AffineStiffnessSums global;
  for (int k = 0; k < 3; k++) global.stiffness_weight[k] = total[k];
  global.virial_weight = total[3];
  global.contacts = total[4];
  const double trace = contact_stress[0] + contact_stress[1] + contact_stress[2];
  isopack::affine_stiffness(global, trace, stiffness);
  // z = 2 N_c / n over the group, as every other entry; the cell's stiffness above is that of
  // every contact (the stress is the whole cell's)
  double group_contacts = global.contacts;
  if (igroup != 0) {    // a group other than all
    const double local_contacts = count_group_contacts();
    MPI_Allreduce(&local_contacts, &group_contacts, 1, MPI_DOUBLE, MPI_SUM, world);
  }
  coordination = 2.0 * group_contacts / static_cast<double>(grain_count);
}

// Calls overlapping(i, j, delta, distance_sq, weight) for every overlapping pair of the fix's half
// list; weight 1/2 where the pair is seen by two ranks (a ghost j with newton off), so that the
// sums over the ranks count each contact once.
template <class Overlapping> void FixPressQuasistatic::for_each_overlapping_pair(Overlapping &&overlapping) const
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *neighbours = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = neighbours[jj] & NEIGHMASK;
      const double delta[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double distance_sq = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
      const double radius_sum = radius[i] + radius[j];
      if (distance_sq >= radius_sum * radius_sum || distance_sq == 0.0) continue;
      overlapping(i, j, delta, distance_sq, (j < nlocal || newton) ? 1.0 : 0.5);
    }
  }
}

isopack::AffineStiffnessSums FixPressQuasistatic::sum_contacts() const
{
  isopack::AffineStiffnessSums sums;
  const double *radius = atom->radius;
  for_each_overlapping_pair([&](int i, int j, const double *delta, double distance_sq, double weight) {
    const double distance = std::sqrt(distance_sq);
    const double normal[3] = {delta[0] / distance, delta[1] / distance, delta[2] / distance};
    const double radius_sum = radius[i] + radius[j];
    sums.add_contact(radius_sum - distance, distance, normal, radius[i] * radius[j] / radius_sum, weight);
  });
  return sums;
}

// This rank's share of the overlapping pairs of two grains of the group.
double FixPressQuasistatic::count_group_contacts() const
{
  const int *mask = atom->mask;
  double contacts = 0.0;
  for_each_overlapping_pair([&](int i, int j, const double *, double, double weight) {
    if ((mask[i] & groupbit) && (mask[j] & groupbit)) contacts += weight;
  });
  return contacts;
}

void FixPressQuasistatic::measure_solid_fraction()
{
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) local += atom->radius[i] * atom->radius[i] * atom->radius[i];
  double total;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  solid_fraction = 4.0 * MathConst::MY_PI / 3.0 * total / (domain->xprd * domain->yprd * domain->zprd);
}

isopack::PackingMeasurement FixPressQuasistatic::measure_grains(double &translational_energy,
                                                                double &rotational_energy)
{
  double **f = atom->f, **torque = atom->torque, **v = atom->v, **omega = atom->omega, **x = atom->x;
  double local_max[2] = {0.0, 0.0};
  // translational, rotational, momentum (3), mass, grains with a non-finite value
  double local_sums[7] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  int local_kinds = 0;
  local_nonfinite.clear();
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double mass = atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
    const double inertia = SPHERE_INERTIA * mass * atom->radius[i] * atom->radius[i];
    for (int k = 0; k < 3; k++) {
      local_max[0] = isopack::max_or_nan(local_max[0], std::fabs(f[i][k]));
      local_max[1] = isopack::max_or_nan(local_max[1], std::fabs(torque[i][k]));
    }
    const int kinds = nonfinite_kinds(x[i], v[i], omega[i], f[i], torque[i]);
    if (kinds) {
      local_kinds |= kinds;
      local_sums[6] += 1.0;
      if (local_nonfinite.size() < NAMED_GRAINS) local_nonfinite.push_back(atom->tag[i]);
    }
    const double translational = 0.5 * mass * (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
    const double rotational =
        0.5 * inertia * (omega[i][0] * omega[i][0] + omega[i][1] * omega[i][1] + omega[i][2] * omega[i][2]);
    local_sums[0] += translational;
    local_sums[1] += rotational;
    for (int k = 0; k < 3; k++) local_sums[2 + k] += mass * v[i][k];
    local_sums[5] += mass;
  }
  double global_max[2], sums[7];
  MPI_Allreduce(local_max, global_max, 2, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(local_sums, sums, 7, MPI_DOUBLE, MPI_SUM, world);
  nonfinite_grains = static_cast<bigint>(sums[6]);
  nonfinite_kinds_all = 0;
  if (nonfinite_grains > 0) MPI_Allreduce(&local_kinds, &nonfinite_kinds_all, 1, MPI_INT, MPI_BOR, world);
  const double mvv2e = force->mvv2e;
  // A uniform translation of the periodic packing is no departure from equilibrium, and it never
  // decays (momentum is conserved): the energy is that of the motion relative to the centre of mass.
  const double momentum_sq = sums[2] * sums[2] + sums[3] * sums[3] + sums[4] * sums[4];
  const double energy[2] = {std::max(sums[0] - 0.5 * momentum_sq / sums[5], 0.0), sums[1]};

  isopack::PackingMeasurement m;
  m.max_force = global_max[0];
  m.max_moment = global_max[1];
  for (int k = 0; k < 3; k++) {
    m.stress[k] = stress[k];
    m.target[k] = target_now[k];
  }
  m.kinetic_energy_per_grain = (energy[0] + energy[1]) * mvv2e / grain_count;
  m.diameter = mean_diameter;
  // P in internal units (energy / volume) so that P a^2 is a force and P a^3 an energy
  for (int k = 0; k < 3; k++) {
    m.stress[k] /= force->nktv2p;
    m.target[k] /= force->nktv2p;
  }
  translational_energy = energy[0] * mvv2e;
  rotational_energy = energy[1] * mvv2e;
  return m;
}

// Sets the spin of the group's grains to zero; returns the rotational energy removed (all ranks).
double FixPressQuasistatic::release_spin_of_group()
{
  double **omega = atom->omega;
  double local = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double mass = atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
    const double inertia = SPHERE_INERTIA * mass * atom->radius[i] * atom->radius[i];
    local += 0.5 * inertia * (omega[i][0] * omega[i][0] + omega[i][1] * omega[i][1] + omega[i][2] * omega[i][2]);
    omega[i][0] = omega[i][1] = omega[i][2] = 0.0;
  }
  double total;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total * force->mvv2e;
}

double FixPressQuasistatic::compute_scalar()
{
  return report.equilibrium() ? 1.0 : 0.0;
}

// n is 0-based; the names (press_quasistatic_outputs.h) are the 1-based indices of f_ID[i].
double FixPressQuasistatic::compute_vector(int n)
{
  using namespace isopack::press_output;
  const double pressure_now = mean_target();
  switch (n + 1) {
    case SIGMA1:
    case SIGMA2:
    case SIGMA3:
      return stress[n + 1 - SIGMA1];
    case RATE1:
    case RATE2:
    case RATE3:
      return strain_rate[n + 1 - RATE1];
    case INERTIA: {
      const double fastest = std::max({std::fabs(strain_rate[0]), std::fabs(strain_rate[1]), std::fabs(strain_rate[2])});
      return isopack::inertia_number(fastest, pressure_now / force->nktv2p, mean_diameter, mean_mass / force->ftm2v);
    }
    case FORCE:
      return report.force_ratio;
    case MOMENT:
      return report.moment_ratio;
    case STRESS_ERROR:
      return report.stress_error;
    case ENERGY:
      return report.energy_ratio;
    case PHI:
      return solid_fraction;
    case SPIN_RELEASES:
      return static_cast<double>(spin_releases);
    case COORDINATION:
      return coordination;
    case ROTATIONAL_ENERGY:
      return rotational_energy_ratio;
    case NETWORK_LOSSES:
      return static_cast<double>(network_losses);
    case STIFFNESS1:
    case STIFFNESS2:
    case STIFFNESS3:
      return stiffness[n + 1 - STIFFNESS1];
    default:
      return 0.0;
  }
}

/* ----------------------------------------------------------------------
   restart: the cell's state. The stress and stiffness are measured again at set-up from the
   restored configuration, which gives the same values as at the end of the step written.
------------------------------------------------------------------------- */

void FixPressQuasistatic::write_restart(FILE *fp)
{
  const double state[RESTART_SIZE] = {strain_rate[0], strain_rate[1], strain_rate[2],
                                      box_rate[0], box_rate[1], box_rate[2],
                                      static_cast<double>(spin_releases), network.carrying ? 1.0 : 0.0,
                                      static_cast<double>(network_losses),
                                      control_stress[0], control_stress[1], control_stress[2],
                                      control_stiffness[0], control_stiffness[1], control_stiffness[2],
                                      static_cast<double>(control_step), static_cast<double>(RESTART_SIZE)};
  if (comm->me == 0) {
    const int size = sizeof(state);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(state, sizeof(double), RESTART_SIZE, fp);
  }
}

void FixPressQuasistatic::restart(char *buf)
{
  const auto *state = reinterpret_cast<const double *>(buf);
  if (state[RESTART_SIZE - 1] != RESTART_SIZE)
    error->all(FLERR, "fix press/quasistatic: restart data of an unknown layout");
  for (int k = 0; k < 3; k++) {
    strain_rate[k] = state[k];
    box_rate[k] = state[3 + k];
  }
  spin_releases = static_cast<bigint>(state[6]);
  network.carrying = state[7] != 0.0;
  network_losses = static_cast<bigint>(state[8]);
  for (int k = 0; k < 3; k++) {
    control_stress[k] = state[9 + k];
    control_stiffness[k] = state[12 + k];
  }
  control_step = static_cast<bigint>(state[15]);
  for (int k = 0; k < RESTART_SIZE; k++)
    if (!std::isfinite(state[k]))
      error->all(FLERR, "fix press/quasistatic: the restart file holds a non-finite cell state (entry {} is {})", k,
                 state[k]);
}
