// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: fix relax/quasistatic (doc/fix_relax_quasistatic.md): the schemes' place in LAMMPS's
   step, the loops over the group, FIRE's time step, the outputs. The arguments are read in
   fix_relax_quasistatic_settings.cpp.
------------------------------------------------------------------------- */

#include "fix_relax_quasistatic.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "modify.h"
#include "output.h"
#include "pair.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

constexpr double SPHERE_INERTIA = 0.4;    // I = 0.4 m r^2, as fix nve/sphere

}    // namespace

// paper adds nothing: the fix is never called during a run, and the run is bit for bit the run without it
int FixRelaxQuasistatic::setmask()
{
  if (scheme == isopack::RelaxScheme::paper) return 0;
  int mask = POST_FORCE;
  if (scheme == isopack::RelaxScheme::fire) mask |= END_OF_STEP;
  return mask;
}

double FixRelaxQuasistatic::variable_value(int index, const std::string &name, const char *keyword)
{
  const double value = input->variable->compute_equal(index);
  if (!std::isfinite(value))
    error->all(FLERR, "fix relax/quasistatic: {} from variable '{}' is {} at step {}; it must be a finite number",
               keyword, name, value, update->ntimestep);
  return value;
}

void FixRelaxQuasistatic::init()
{
  if (scheme == isopack::RelaxScheme::paper) return;
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix relax/quasistatic does not support run_style respa");
  auto bind = [&](const std::string &name, const char *keyword) {
    if (name.empty()) return -1;
    const int index = input->variable->find(name.c_str());
    if (index < 0)
      error->all(FLERR, "fix relax/quasistatic: variable '{}' given for {} does not exist", name, keyword);
    if (!input->variable->equalstyle(index))
      error->all(FLERR, "fix relax/quasistatic: variable '{}' given for {} must be equal-style", name, keyword);
    return index;
  };
  contact_index = bind(contact_variable, "contact");
  gate_index = bind(gate_variable, "gate");
  // a fix that changes forces after this one would act on forces this scheme did not see
  bool after = false;
  for (const auto &other : modify->get_fix_list()) {
    if (after && (other->setmask() & POST_FORCE) && comm->me == 0)
      error->warning(FLERR, "fix relax/quasistatic: fix {} changes forces after it; define it before fix {}", other->id,
                     id);
    if (other == this) after = true;
  }
}

void FixRelaxQuasistatic::setup(int)
{
  if (scheme == isopack::RelaxScheme::paper) return;
  if (contact_index >= 0) {
    contact_time = variable_value(contact_index, contact_variable, "contact");
    if (!(contact_time > 0.0))
      error->all(FLERR, "fix relax/quasistatic: contact from variable '{}' is {} at step {}; it must be a time > 0",
                 contact_variable, contact_time, update->ntimestep);
  }
  start_dt = update->dt;
  isopack::fire_start(fire, fire_parameters, start_dt);
  fire_running = false;
}

bool FixRelaxQuasistatic::gate_open()
{
  if (gate_index < 0) return true;
  last_gate = variable_value(gate_index, gate_variable, "gate");
  return last_gate != 0.0;
}

/* ----------------------------------------------------------------------
   After the force evaluation, before the second half kick: the stored velocities are those of the
   half step, the forces those of the new positions. Forces and torques are left as they are.
------------------------------------------------------------------------- */

void FixRelaxQuasistatic::post_force(int)
{
  if (!gate_open()) {
    if (fire_running) {
      // the gate closed: FIRE starts afresh when it opens again, at the time step of the set-up
      isopack::fire_start(fire, fire_parameters, start_dt);
      fire_running = false;
    }
    return;
  }
  applied_steps++;
  switch (scheme) {
    case isopack::RelaxScheme::drag:
      apply_drag();
      break;
    case isopack::RelaxScheme::cundall:
      apply_cundall();
      break;
    case isopack::RelaxScheme::fire:
      apply_fire();
      break;
    case isopack::RelaxScheme::paper:
      break;
  }
}

void FixRelaxQuasistatic::apply_drag()
{
  const double factor = isopack::drag_factor(strength / contact_time, update->dt);
  double **v = atom->v, **omega = atom->omega;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit)
      for (int k = 0; k < 3; k++) {
        v[i][k] *= factor;
        omega[i][k] *= factor;
      }
}

void FixRelaxQuasistatic::apply_cundall()
{
  double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  const double *rmass = atom->rmass, *radius = atom->radius;
  const int *mask = atom->mask;
  const double dt = update->dt * force->ftm2v;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      const double dt_over_mass = dt / rmass[i];
      const double dt_over_inertia = dt_over_mass / (SPHERE_INERTIA * radius[i] * radius[i]);
      for (int k = 0; k < 3; k++) {
        v[i][k] = isopack::cundall_velocity(v[i][k], f[i][k], strength, dt_over_mass);
        omega[i][k] = isopack::cundall_velocity(omega[i][k], torque[i][k], strength, dt_over_inertia);
      }
    }
}

void FixRelaxQuasistatic::apply_fire()
{
  if (!fire_running) {
    isopack::fire_start(fire, fire_parameters, update->dt);
    fire_running = true;
  }
  double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  const double *rmass = atom->rmass, *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  // power, |u|^2, |g|^2 in mass-weighted coordinates (relaxation.h)
  double local[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      const double mass = rmass[i];
      const double inertia = SPHERE_INERTIA * mass * radius[i] * radius[i];
      for (int k = 0; k < 3; k++) {
        local[0] += f[i][k] * v[i][k] + torque[i][k] * omega[i][k];
        local[1] += mass * v[i][k] * v[i][k] + inertia * omega[i][k] * omega[i][k];
        local[2] += f[i][k] * f[i][k] / mass + torque[i][k] * torque[i][k] / inertia;
      }
    }
  double total[3];
  MPI_Allreduce(local, total, 3, MPI_DOUBLE, MPI_SUM, world);
  // F/m and v are in the same units up to ftm2v (1 in SI): |u|/|g| carries the rest
  total[2] *= force->ftm2v * force->ftm2v;
  const isopack::FireMixing mixing = isopack::fire_step(fire, fire_parameters, total[0], total[1], total[2]);
  if (mixing.stop) fire_stops++;
  const double push = mixing.push * force->ftm2v;
  const isopack::FireMixing scaled{mixing.stop, mixing.keep, push};
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      const double inverse_mass = 1.0 / rmass[i];
      isopack::fire_mix(v[i], f[i], inverse_mass, scaled);
      isopack::fire_mix(omega[i], torque[i], inverse_mass / (SPHERE_INERTIA * radius[i] * radius[i]), scaled);
    }
}

// FIRE's time step for the next step, set between steps (as fix dt/reset does)
void FixRelaxQuasistatic::end_of_step()
{
  if (scheme != isopack::RelaxScheme::fire) return;
  const double wanted = fire_running ? fire.dt : start_dt;
  if (wanted != update->dt) set_time_step(wanted);
}

void FixRelaxQuasistatic::set_time_step(double dt)
{
  update->update_time();
  update->dt = dt;
  if (force->pair) force->pair->reset_dt();
  for (auto &ifix : modify->get_fix_list()) ifix->reset_dt();
  output->reset_dt();
}

// the next run starts at the time step the deck set, whatever FIRE made of it
void FixRelaxQuasistatic::post_run()
{
  if (scheme == isopack::RelaxScheme::fire && start_dt > 0.0 && update->dt != start_dt) set_time_step(start_dt);
  fire_running = false;
}

double FixRelaxQuasistatic::compute_vector(int n)
{
  switch (n) {
    case 0:
      return scheme == isopack::RelaxScheme::fire ? fire.alpha : 0.0;
    case 1:
      return update->dt;
    case 2:
      return static_cast<double>(fire_stops);
    case 3:
      return static_cast<double>(applied_steps);
    case 4:
      return gate_index >= 0 ? last_gate : 1.0;
    default:
      return 0.0;
  }
}
