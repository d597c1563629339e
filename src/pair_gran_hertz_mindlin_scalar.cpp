// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md), its scalar loop and the
   measurement interface: the set-up evaluation and the runs that record their contacts (for compute
   packing and compute contact/local) or tally the dissipation evaluate the law of contact_law.h one
   contact at a time, with the stages the batched loop calls.
------------------------------------------------------------------------- */

#include "pair_gran_hertz_mindlin_loops.h"

#include "cell_controller.h"

#include "atom.h"
#include "compute.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using isopack::ContactState;
using isopack::TangentialHistory;
using isopack::Vec;

void PairGranHertzMindlin::request_contact_records(const std::string &compute_id)
{
  for (const auto &id : record_requesters)
    if (id == compute_id) return;
  record_requesters.push_back(compute_id);
}

void PairGranHertzMindlin::require_current_records(const std::string &reader) const
{
  if (records_timestep != update->ntimestep)
    error->all(FLERR,
               "{}: contacts were last recorded at step {}, not at the current step {}; evaluate the pair "
               "style first (e.g. run 0); during a run, use it from output or a fix that schedules its steps "
               "(thermo, dump, fix ave/time, fix halt, fix print)",
               reader, records_timestep, update->ntimestep);
}

bool PairGranHertzMindlin::contact_records_wanted() const
{
  if (record_requesters.empty()) return false;
  // the last step too, so that a compute read after a run (library, Python) is current
  if (update->setupflag || update->ntimestep == update->laststep) return true;
  for (const auto &id : record_requesters) {
    Compute *requester = modify->get_compute_by_id(id);
    if (requester && requester->matchstep(update->ntimestep)) return true;
  }
  return false;
}

void PairGranHertzMindlin::compute_scalar(int eflag, const double *gradient, bool affine, bool advance)
{
  double **v = atom->v;
  double **omega = atom->omega;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  update_near_pairs();
  for_each_touching_pair<false>([&](int i, int j, double delx, double dely, double delz, double rsq,
                                    double *history_values) {
    const double distance = std::sqrt(rsq);
    const isopack::Grain grain_i = {{v[i][0], v[i][1], v[i][2]}, {omega[i][0], omega[i][1], omega[i][2]},
                                    radius[i], rmass[i]};
    const isopack::Grain grain_j = {{v[j][0], v[j][1], v[j][2]}, {omega[j][0], omega[j][1], omega[j][2]},
                                    radius[j], rmass[j]};
    const Vec delta = {delx, dely, delz};
    const Vec affine_velocity = affine ? isopack::affine_velocity(gradient, delta) : Vec{0.0, 0.0, 0.0};
    const ContactState state = isopack::contact_state(delta, distance, grain_i, grain_j, affine_velocity);

    TangentialHistory contact_history = TangentialHistory::load(history_values);
    const isopack::ContactForce contact =
        isopack::evaluate_contact(contact_coeffs[type[i]][type[j]], options, state, dt, contact_history, advance);
    if (advance) contact_history.store(history_values);

    const isopack::GrainLoads loads = isopack::grain_loads(state, contact);
    const Vec total = loads.force_on_i;
    const double force_on_i[3] = {total.x, total.y, total.z};
    const double torque_on_i[3] = {loads.torque_on_i.x, loads.torque_on_i.y, loads.torque_on_i.z};
    const double torque_on_j[3] = {loads.torque_on_j.x, loads.torque_on_j.y, loads.torque_on_j.z};
    add_pair_loads(atom->f[0], atom->torque[0], i, j, newton_pair || j < nlocal, force_on_i, torque_on_i,
                   torque_on_j);
    if (sum_contact_virial) contact_virial.add(delx, dely, delz, total.x, total.y, total.z);

    const bool counted = newton_pair || j < nlocal || tag[i] < tag[j];
    if (sum_stiffness && counted) {
      const double normal[3] = {state.normal.x, state.normal.y, state.normal.z};
      stiffness_sums->add_contact_radius(contact.contact_radius, state.overlap, distance, normal);
    }
    if (options.track_dissipation && advance && counted)
      local_dissipation += contact.dissipation_rate * dt + contact.stiffness_loss;

    const double energy = eflag || recording ? isopack::contact_energy(contact, state.overlap) : 0.0;
    if (evflag) ev_tally_xyz(i, j, nlocal, newton_pair, energy, 0.0, total.x, total.y, total.z, delx, dely, delz);
    if (recording) record_contact(i, j, tag, counted, state, contact, energy);
  });
}

void PairGranHertzMindlin::record_contact(int i, int j, const tagint *tag, bool counted,
                                          const ContactState &state, const isopack::ContactForce &contact,
                                          double energy)
{
  isopack::ContactRecord record;
  record.i = i;
  record.j = j;
  record.tag_i = tag[i];
  record.tag_j = tag[j];
  record.normal_force = contact.normal_force;
  record.viscous_force = contact.viscous_force;
  record.tangential[0] = contact.tangential_force.x;
  record.tangential[1] = contact.tangential_force.y;
  record.tangential[2] = contact.tangential_force.z;
  record.overlap = state.overlap;
  record.normal[0] = state.normal.x;
  record.normal[1] = state.normal.y;
  record.normal[2] = state.normal.z;
  record.tangential_stiffness = contact.tangential_stiffness;
  record.energy = energy;
  record.sliding = contact.sliding;
  // With newton off a contact with a ghost j is seen by the owners of both atoms.
  record.counted = counted;
  records.push_back(record);
}
