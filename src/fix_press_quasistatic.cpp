/* ----------------------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md): the cell step, its place in
   LAMMPS's step, the outputs and the restart. The keywords are read in
   fix_press_quasistatic_settings.cpp, the packing is measured in fix_press_quasistatic_measure.cpp.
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
#include "irregular.h"
#include "math_const.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

int FixPressQuasistatic::setmask()
{
  int mask = POST_INTEGRATE | END_OF_STEP;
  if (force_reneighbor) mask |= PRE_EXCHANGE;
  return mask;
}

void FixPressQuasistatic::check_box()
{
  if (domain->dimension != 3)
    error->all(FLERR, "fix press/quasistatic needs a 3d simulation (dimension 3): it controls the three cell lengths");
  if (!domain->xperiodic || !domain->yperiodic || !domain->zperiodic)
    error->all(FLERR, "fix press/quasistatic needs a box periodic in x, y and z (boundary p p p)");
}

// A shear rate needs tilts to move; a triclinic cell without one keeps its tilts.
void FixPressQuasistatic::check_controls()
{
  if (any_sheared() && !domain->triclinic)
    for (int k = 0; k < 3; k++)
      if (sheared[k])
        error->all(FLERR, "fix press/quasistatic: '{} rate' needs a triclinic cell (create_box with a prism region, or "
                          "change_box all triclinic), and this one is orthogonal", TILT_NAME[k]);
}

bool FixPressQuasistatic::any_sheared() const
{
  return sheared[0] || sheared[1] || sheared[2];
}

// The cell is strained at an imposed rate: some axis is `rate` or some tilt is sheared. (A `fixed`
// axis alone imposes no motion: an oedometric step ends at rest, as an isotropic one.)
bool FixPressQuasistatic::driven() const
{
  for (const auto mode : control)
    if (mode == isopack::AxisControl::rate) return true;
  return any_sheared();
}

void FixPressQuasistatic::update_targets()
{
  for (int k = 0; k < 3; k++)
    if (control[k] == isopack::AxisControl::stress) target_now[k] = current(targets[k], AXIS_NAME[k], true);
  if (reference_given) reference_now = current(reference, "pref", true);
  cell.imax = current(imax, "imax", true);
}

// P_ref: the mean of the stress-controlled targets, or pref when no axis is stress-controlled.
double FixPressQuasistatic::mean_target() const
{
  bool controlled[3];
  for (int k = 0; k < 3; k++) controlled[k] = control[k] == isopack::AxisControl::stress;
  return isopack::reference_pressure(target_now, controlled, reference_now);
}

// An imposed inertia number as a rate, in the units of the step: I sqrt(a P_ref / m).
double FixPressQuasistatic::inertia_rate(double inertia) const
{
  return isopack::imposed_strain_rate(inertia, mean_target() / force->nktv2p, mean_diameter, mean_mass / force->ftm2v);
}

void FixPressQuasistatic::init()
{
  check_box();
  check_controls();
  if (!force->pair)
    error->all(FLERR, "fix press/quasistatic needs a pair style for the contacts (e.g. pair_style gran/hertz/mindlin)");
  for (int k = 0; k < 3; k++) {
    bind_variable(targets[k], AXIS_NAME[k]);
    bind_variable(axis_inertia[k], AXIS_NAME[k]);
    bind_variable(shear_inertia[k], TILT_NAME[k]);
  }
  bind_variable(reference, "pref");
  bind_variable(imax, "imax");

  pressure = modify->get_compute_by_id(id_press);
  if (!pressure) error->all(FLERR, "fix press/quasistatic: its pressure compute {} is missing", id_press);

  // the set-up force evaluation of a run comes before setup(): after read_restart it must already see
  // the cell's rate restored from the file, as the continuous run sees that of its last step
  publish_box_rate();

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
  isopack::VelocityGradient gradient;
  for (int k = 0; k < 3; k++) {
    switch (control[k]) {
      case isopack::AxisControl::stress:
        strain_rate[k] = isopack::controlled_strain_rate(strain_rate[k], control_stress[k] / nktv2p,
                                                         target_now[k] / nktv2p, control_stiffness[k] / nktv2p,
                                                         pressure_now, mean_diameter, mass, update->dt, cell,
                                                         &error_integral[k]);
        break;
      case isopack::AxisControl::rate:
        strain_rate[k] = inertia_rate(current(axis_inertia[k], AXIS_NAME[k], false));
        break;
      case isopack::AxisControl::fixed:
        strain_rate[k] = 0.0;
        break;
    }
    shear_rate[k] = sheared[k] ? inertia_rate(current(shear_inertia[k], TILT_NAME[k], false)) : 0.0;
    gradient.rate[k] = strain_rate[k];
    gradient.shear[k] = shear_rate[k];
    shear_strain[k] += shear_rate[k] * update->dt;
  }
  remap_cell(isopack::advance_shape(cell_shape(), gradient, update->dt));
}

isopack::CellShape FixPressQuasistatic::cell_shape() const
{
  isopack::CellShape shape;
  for (int k = 0; k < 3; k++) shape.length[k] = domain->prd[k];
  shape.tilt[isopack::YZ] = domain->yz;
  shape.tilt[isopack::XZ] = domain->xz;
  shape.tilt[isopack::XY] = domain->xy;
  return shape;
}

// The new shape about the cell's centre (the tilts only on a triclinic cell).
void FixPressQuasistatic::apply_shape(const isopack::CellShape &shape)
{
  for (int k = 0; k < 3; k++) {
    if (shape.length[k] == domain->prd[k]) continue;    // a held side keeps its bounds to the last bit
    const double centre = 0.5 * (domain->boxlo[k] + domain->boxhi[k]);
    domain->boxlo[k] = centre - 0.5 * shape.length[k];
    domain->boxhi[k] = centre + 0.5 * shape.length[k];
  }
  if (domain->triclinic) {
    domain->yz = shape.tilt[isopack::YZ];
    domain->xz = shape.tilt[isopack::XZ];
    domain->xy = shape.tilt[isopack::XY];
  }
  domain->set_global_box();
  domain->set_local_box();
}

void FixPressQuasistatic::remap_cell(const isopack::CellShape &shape)
{
  const int nlocal = atom->nlocal;
  domain->x2lamda(nlocal);
  for (int k = 0; k < 3; k++)
    box_rate[k] = (shape.length[k] - domain->prd[k]) / update->dt;    // LAMMPS: rate of the box lengths
  apply_shape(shape);
  domain->lamda2x(nlocal);
  publish_box_rate();
}

// domain->h_rate: dL/dt of the lengths, and of the tilts the rates whose (dh/dt) h^-1 has exactly
// the imposed shear rates (cell_controller.h, tilt_rates), so that a pair style's affine velocity
// L r is that of the cell.
void FixPressQuasistatic::publish_box_rate()
{
  for (int k = 0; k < 3; k++) {
    domain->h_rate[k] = box_rate[k];
    domain->h_ratelo[k] = -0.5 * box_rate[k];
  }
  if (!domain->triclinic) return;
  isopack::tilt_rates(cell_shape(), box_rate, shear_rate, tilt_rate);
  for (int k = 0; k < 3; k++) domain->h_rate[3 + k] = tilt_rate[k];
}

/* ----------------------------------------------------------------------
   a tilt past half a side: the same lattice with other edges (LAMMPS's fix deform, flip yes). The
   test is made on the reneighbouring steps, before the atoms are exchanged: atoms are wrapped into
   the flipped cell and migrated, and the neighbour lists built anew by the reneighbouring that
   follows. Positions, forces and the contact history do not change.
------------------------------------------------------------------------- */

void FixPressQuasistatic::pre_exchange()
{
  flip_cell_if_needed();
}

void FixPressQuasistatic::flip_cell_if_needed()
{
  if (!flip_enabled || !any_sheared()) return;
  const isopack::TiltFlip flip = isopack::flip_tilts(cell_shape());
  if (!flip.any) return;
  apply_shape(flip.shape);
  domain->image_flip(flip.change[isopack::XY], flip.change[isopack::XZ], flip.change[isopack::YZ]);
  domain->remap_all();
  domain->x2lamda(atom->nlocal);
  irregular->migrate_atoms();
  domain->lamda2x(atom->nlocal);
  publish_box_rate();
  flips++;
}

void FixPressQuasistatic::end_of_step()
{
  measure();
  keep_for_control();
  // the next step's tilt may pass half a side: reneighbour then, and flip in pre_exchange
  if (force_reneighbor) {
    isopack::VelocityGradient next;
    for (int k = 0; k < 3; k++) {
      next.rate[k] = strain_rate[k];
      next.shear[k] = shear_rate[k];
    }
    if (isopack::flip_tilts(isopack::advance_shape(cell_shape(), next, update->dt)).any)
      next_reneighbor = update->ntimestep + 1;
  }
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
  double totals[STEP_SUMS], largest[2];
  reduce_step_sums(totals, largest);
  measure_stress(totals);
  measure_contacts(totals);
  solid_fraction = 4.0 * MathConst::MY_PI / 3.0 * totals[CUBED_RADII] / (domain->xprd * domain->yprd * domain->zprd);

  double translational_energy = 0.0, rotational_energy = 0.0;
  isopack::PackingMeasurement grains = measure_grains(totals, largest, translational_energy, rotational_energy);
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
      const double fastest = std::max({std::fabs(strain_rate[0]), std::fabs(strain_rate[1]), std::fabs(strain_rate[2]),
                                       std::fabs(shear_rate[0]), std::fabs(shear_rate[1]), std::fabs(shear_rate[2])});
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
    case SIGMA_YZ:
    case SIGMA_XZ:
    case SIGMA_XY:
      return shear_stress[n + 1 - SIGMA_YZ];
    case STRAIN1:
    case STRAIN2:
    case STRAIN3:
      return -std::log(domain->prd[n + 1 - STRAIN1] / reference_length[n + 1 - STRAIN1]);
    case VOLUMETRIC_STRAIN:
      return -std::log(domain->xprd * domain->yprd * domain->zprd /
                       (reference_length[0] * reference_length[1] * reference_length[2]));
    case GAMMA_YZ:
    case GAMMA_XZ:
    case GAMMA_XY:
      return shear_strain[n + 1 - GAMMA_YZ];
    case RATE_YZ:
    case RATE_XZ:
    case RATE_XY:
      return shear_rate[n + 1 - RATE_YZ];
    case PREF:
      return pressure_now;
    case FLIPS:
      return static_cast<double>(flips);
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
  // the first 16 entries and the layout marker at 16 are those of the isotropic layout (17 entries)
  const double state[RESTART_SIZE] = {strain_rate[0], strain_rate[1], strain_rate[2],
                                      box_rate[0], box_rate[1], box_rate[2],
                                      static_cast<double>(spin_releases), network.carrying ? 1.0 : 0.0,
                                      static_cast<double>(network_losses),
                                      control_stress[0], control_stress[1], control_stress[2],
                                      control_stiffness[0], control_stiffness[1], control_stiffness[2],
                                      static_cast<double>(control_step), static_cast<double>(RESTART_SIZE),
                                      reference_length[0], reference_length[1], reference_length[2],
                                      shear_strain[0], shear_strain[1], shear_strain[2],
                                      shear_rate[0], shear_rate[1], shear_rate[2], static_cast<double>(flips),
                                      error_integral[0], error_integral[1], error_integral[2]};
  if (comm->me == 0) {
    const int size = sizeof(state);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(state, sizeof(double), RESTART_SIZE, fp);
  }
}

// Restart files of the isotropic layout (before mixed control) hold the first 16 entries only: the
// strains then start from the cell as it is, as with origin here. Those of mixed control before its
// integral action (27 entries) start the integral from 0.
void FixPressQuasistatic::restart(char *buf)
{
  const auto *state = reinterpret_cast<const double *>(buf);
  const double layout = state[RESTART_SIZE_ISOTROPIC - 1];
  if (layout != RESTART_SIZE && layout != RESTART_SIZE_ISOTROPIC && layout != RESTART_SIZE_NO_INTEGRAL)
    error->all(FLERR, "fix press/quasistatic: restart data of an unknown layout");
  const int size = static_cast<int>(layout);
  for (int k = 0; k < size; k++)
    if (!std::isfinite(state[k]))
      error->all(FLERR, "fix press/quasistatic: the restart file holds a non-finite cell state (entry {} is {})", k,
                 state[k]);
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
  if (size == RESTART_SIZE_ISOTROPIC) return;
  for (int k = 0; k < 3; k++) {
    if (!origin_here) {
      reference_length[k] = state[17 + k];
      shear_strain[k] = state[20 + k];
    }
    shear_rate[k] = state[23 + k];
  }
  flips = static_cast<bigint>(state[26]);
  if (size == RESTART_SIZE_NO_INTEGRAL) return;
  for (int k = 0; k < 3; k++) error_integral[k] = state[27 + k];
}
