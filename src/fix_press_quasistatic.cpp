// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md): the cell step, its place in
   LAMMPS's step, the remap of the atoms and the flips. The keywords are read in
   fix_press_quasistatic_settings.cpp, the packing is measured in fix_press_quasistatic_measure.cpp,
   the outputs and the restart are in fix_press_quasistatic_outputs.cpp.
------------------------------------------------------------------------- */

#include "fix_press_quasistatic.h"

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
  if (integrate) mask |= INITIAL_INTEGRATE | FINAL_INTEGRATE;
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

  plan_integration();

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
  kicked_sums_step = -1;    // the atoms may have changed since the last step's pass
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
  if (!fused_remap) remap_cell(next_cell_shape(), false);
}

// The cell's shape at the end of this step: its velocity gradient from the stress and stiffness
// kept for control, and the imposed rates.
isopack::CellShape FixPressQuasistatic::next_cell_shape()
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
  return isopack::advance_shape(cell_shape(), gradient, update->dt);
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

// The atoms follow the cell affinely (affine_remap.h: LAMMPS's x2lamda and lamda2x in one pass),
// after the first half step of the grains or, with `integrate yes` and nothing between, with it.
void FixPressQuasistatic::remap_cell(const isopack::CellShape &shape, bool with_first_half_step)
{
  double old_inverse[6], old_low[3];
  for (int k = 0; k < 6; k++) old_inverse[k] = domain->h_inv[k];
  for (int k = 0; k < 3; k++) old_low[k] = domain->boxlo[k];
  for (int k = 0; k < 3; k++)
    box_rate[k] = (shape.length[k] - domain->prd[k]) / update->dt;    // LAMMPS: rate of the box lengths
  apply_shape(shape);
  const isopack::AffineRemap remap(old_inverse, old_low, domain->h, domain->boxlo);
  if (with_first_half_step) first_half_step(&remap);
  else remap_atoms(remap);
  publish_box_rate();
}

void FixPressQuasistatic::remap_atoms(const isopack::AffineRemap &remap)
{
  double *__restrict x = atom->x[0];
  const int nlocal = atom->nlocal;
  const isopack::AffineRemap map = remap;    // a local copy: its members stay in registers
  for (int i = 0; i < nlocal; i++) map.apply(&x[3 * i]);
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
