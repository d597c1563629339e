// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md), its batched loop.
   The common time step (advance, no records, no dissipation tally) evaluates the touching pairs in
   batches: a scalar pass gathers them into structure-of-arrays form (contact_batch.h), a loop over
   the batch calls the stages of the law (contact_law.h), vectorised by the compiler, and a scalar
   pass scatters forces, torques and history in the original order, so that every sum is accumulated
   in the same order as by the scalar loop (pair_gran_hertz_mindlin_scalar.cpp): the same bits.
------------------------------------------------------------------------- */

#include "pair_gran_hertz_mindlin_loops.h"

#include "cell_controller.h"
#include "contact_batch.h"

#include "atom.h"
#include "force.h"

using namespace LAMMPS_NS;

namespace {

using isopack::BATCH;
using isopack::BatchParameters;
using isopack::ContactBatch;

ISOPACK_BATCH_CLONES
void evaluate_batch(ContactBatch *__restrict b, int n, const BatchParameters &p)
{
  isopack::evaluate_batch_kernel(b, n, p);
}

// The cell fix's stiffness sums (cell_controller.h) of a batch: their terms in a loop the compiler
// vectorises, before the scatter, which adds them contact by contact in gather order, as the scalar
// loop does (the same bits), along with the forces: one pass over the batch for both.
// terms: the stiffness weights along x, y, z, then the virial weight.
ISOPACK_BATCH_CLONES
void stiffness_terms(const ContactBatch *__restrict b, int count, double (*__restrict terms)[BATCH])
{
  using Sums = isopack::AffineStiffnessSums;
  for (int k = 0; k < count; k++) {
    const double weighted_radius = 1.0 * b->contact_radius[k];    // weight 1, as add_contact_radius's default
    terms[0][k] = Sums::stiffness_term(weighted_radius, b->distance[k], b->nx[k]);
    terms[1][k] = Sums::stiffness_term(weighted_radius, b->distance[k], b->ny[k]);
    terms[2][k] = Sums::stiffness_term(weighted_radius, b->distance[k], b->nz[k]);
    terms[3][k] = Sums::virial_term(weighted_radius, b->overlap[k], b->distance[k]);
  }
}

// The batch's contacts into the lanes of the contacts' virial (contact_virial.h): contact k into lane
// k % 8, which is the lane of the scalar loop, since every batch but the last is 64 contacts; whole
// groups of 8 in a loop the compiler vectorises, the lanes in registers through it, the rest one by one.
ISOPACK_BATCH_CLONES
void add_batch_virial(const ContactBatch *__restrict b, int count, isopack::ContactVirial &virial)
{
  constexpr int LANES = isopack::ContactVirial::LANES;
  static_assert(BATCH % LANES == 0, "a full batch must end on the last lane");
  double sums[6][LANES];
  for (int m = 0; m < 6; m++)
    for (int lane = 0; lane < LANES; lane++) sums[m][lane] = virial.lanes[m][lane];
  auto add = [&sums, b](int lane, int k) {
    isopack::ContactVirial::add_terms(sums, lane, b->dx[k], b->dy[k], b->dz[k], b->fx[k], b->fy[k], b->fz[k]);
  };
  const int whole = count - count % LANES;
  for (int group = 0; group < whole; group += LANES) {
#pragma omp simd
    for (int lane = 0; lane < LANES; lane++) add(lane, group + lane);
  }
  for (int k = whole; k < count; k++) add(k - whole, k);
  for (int m = 0; m < 6; m++)
    for (int lane = 0; lane < LANES; lane++) virial.lanes[m][lane] = sums[m][lane];
  virial.contacts += count;
}

// Forces, torques and history of a batch to the atoms and the contacts, in gather order. A free
// function with restrict pointers and no calls: the compiler need not reload the batch after every
// store to f. The pairs of one atom i follow each other (LAMMPS's half list is by i): its force and
// torque are summed in registers while i stays, and stored when it changes, which spares a chain of
// store, reload and add through memory from one contact to the next. The additions are those of
// add_pair_loads in the same order (i is never the j of its own pairs): the same bits.
template <bool stiffness>
void scatter_batch(const ContactBatch *__restrict b, int count, double *__restrict f, double *__restrict torque,
                   int nlocal, int newton_pair, const double (*__restrict terms)[BATCH],
                   isopack::AffineStiffnessSums *sums, const tagint *tag)
{
  if (count == 0) return;
  // the stiffness sums in registers through the loop: x, y, z, virial, contacts
  double running[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  if (stiffness) {
    for (int d = 0; d < 3; d++) running[d] = sums->stiffness_weight[d];
    running[3] = sums->virial_weight;
    running[4] = sums->contacts;
  }
  int current = b->atoms[0][0];
  double force_i[3], torque_i[3];
  for (int d = 0; d < 3; d++) {
    force_i[d] = f[3 * current + d];
    torque_i[d] = torque[3 * current + d];
  }
  for (int k = 0; k < count; k++) {
    const int i = b->atoms[k][0], j = b->atoms[k][1];
    b->store_history(k, b->history_location[k]);
    // a contact with a ghost j and newton off is counted by the rank of the lower tag
    if (stiffness && (newton_pair || j < nlocal || tag[i] < tag[j])) {
      for (int m = 0; m < 4; m++) running[m] += terms[m][k];
      running[4] += 1.0;
    }
    if (i != current) {
      for (int d = 0; d < 3; d++) {
        f[3 * current + d] = force_i[d];
        torque[3 * current + d] = torque_i[d];
        force_i[d] = f[3 * i + d];
        torque_i[d] = torque[3 * i + d];
      }
      current = i;
    }
    const double force_on_i[3] = {b->fx[k], b->fy[k], b->fz[k]};
    const double torque_on_i[3] = {b->tix[k], b->tiy[k], b->tiz[k]};
    const double torque_on_j[3] = {b->tjx[k], b->tjy[k], b->tjz[k]};
    for (int d = 0; d < 3; d++) {
      force_i[d] += force_on_i[d];
      torque_i[d] += torque_on_i[d];
    }
    if (!(newton_pair || j < nlocal)) continue;    // with newton off, a ghost j gets nothing (add_pair_loads)
    for (int d = 0; d < 3; d++) {
      f[3 * j + d] -= force_on_i[d];
      torque[3 * j + d] += torque_on_j[d];
    }
  }
  for (int d = 0; d < 3; d++) {
    f[3 * current + d] = force_i[d];
    torque[3 * current + d] = torque_i[d];
  }
  if (!stiffness) return;
  for (int d = 0; d < 3; d++) sums->stiffness_weight[d] = running[d];
  sums->virial_weight = running[3];
  sums->contacts = running[4];
}

}    // namespace

void PairGranHertzMindlin::compute_batched(int eflag, const double *gradient, bool affine)
{
  if (!batch) {
    batch = std::make_unique<ContactBatch>();
    batch_parameters = std::make_unique<BatchParameters>();
  }
  batch_parameters->dt = dt;
  for (int k = 0; k < 6; k++) batch_parameters->gradient[k] = gradient[k];
  batch_parameters->affine = affine;
  batch_parameters->rescale = options.rescale;
  batch_parameters->coulomb_total = options.coulomb_total;
  batch_parameters->uniform_coefficients = uniform_coefficients();
  batch_parameters->contact_outputs = sum_stiffness || eflag;
  const isopack::ContactCoefficients &c = contact_coeffs[1][1];
  batch_parameters->modulus = c.effective_modulus;
  batch_parameters->shear_modulus = c.effective_shear_modulus;
  batch_parameters->friction = c.friction;
  batch_parameters->damping = c.damping_ratio;

  update_near_pairs();
  batch_parameters->uniform_grains = near_pairs.uniform_grains;
  batch_parameters->radius = near_pairs.radius;
  batch_parameters->mass = near_pairs.mass;
  const int count = near_pairs.uniform_grains ? gather_touching_pairs<true>(eflag) : gather_touching_pairs<false>(eflag);
  if (count) flush_batch(count, eflag);
}

bool PairGranHertzMindlin::uniform_coefficients() const
{
  const isopack::ContactCoefficients &first = contact_coeffs[1][1];
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      const isopack::ContactCoefficients &c = contact_coeffs[i][j];
      if (c.effective_modulus != first.effective_modulus || c.effective_shear_modulus != first.effective_shear_modulus ||
          c.friction != first.friction || c.damping_ratio != first.damping_ratio)
        return false;
    }
  }
  return true;
}

// Gathers the touching pairs into the batch, evaluating and emptying it whenever it is full;
// returns the fill left for the last evaluation. uniform_grains: no radii and masses to gather.
template <bool uniform_grains> int PairGranHertzMindlin::gather_touching_pairs(int eflag)
{
  ContactBatch &b = *batch;
  const double *__restrict vf = atom->v[0];
  const double *__restrict wf = atom->omega[0];
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *type = atom->type;
  const bool uniform = batch_parameters->uniform_coefficients;
  int count = 0;
  for_each_touching_pair<uniform_grains>([&](int i, int j, double delx, double dely, double delz, double,
                                             double *history) {
    const int k = count++;
    b.set_atoms(k, i, j);
    b.history_location[k] = history;
    if (uniform_grains)
      b.set_contact_uniform(k, delx, dely, delz, &vf[3 * i], &vf[3 * j], &wf[3 * i], &wf[3 * j]);
    else
      b.set_contact(k, delx, dely, delz, &vf[3 * i], &vf[3 * j], &wf[3 * i], &wf[3 * j], radius[i], radius[j],
                    rmass[i], rmass[j]);
    if (!uniform) {
      const isopack::ContactCoefficients &c = contact_coeffs[type[i]][type[j]];
      b.modulus[k] = c.effective_modulus;
      b.shear_modulus[k] = c.effective_shear_modulus;
      b.friction[k] = c.friction;
      b.damping[k] = c.damping_ratio;
    }
    b.load_history(k, history);
    if (count == BATCH) {
      flush_batch(count, eflag);
      count = 0;
    }
  });
  return count;
}

// Evaluates the batch and scatters its results in gather order, so that every sum on an atom is
// accumulated in the order of the scalar loop (bitwise the same forces).
void PairGranHertzMindlin::flush_batch(int count, int eflag)
{
  ContactBatch &b = *batch;
  evaluate_batch(&b, count, *batch_parameters);
  if (sum_stiffness) {
    double terms[4][BATCH];
    stiffness_terms(&b, count, terms);
    scatter_batch<true>(&b, count, atom->f[0], atom->torque[0], atom->nlocal, force->newton_pair, terms,
                        stiffness_sums.get(), atom->tag);
  } else {
    scatter_batch<false>(&b, count, atom->f[0], atom->torque[0], atom->nlocal, force->newton_pair, nullptr, nullptr,
                         atom->tag);
  }
  if (sum_contact_virial) add_batch_virial(&b, count, contact_virial);
  if (evflag)
    for (int k = 0; k < count; k++) tally_batch_entry(k, eflag);
}

// Energy and virial of one contact (the steps that ask for them: thermo, a compute's, ...).
void PairGranHertzMindlin::tally_batch_entry(int k, int eflag)
{
  const ContactBatch &b = *batch;
  const int i = b.atoms[k][0], j = b.atoms[k][1];
  double energy = 0.0;
  if (eflag) {
    isopack::ContactForce contact;
    contact.normal_force = b.normal_force[k];
    contact.tangential_force = {b.history[k][0], b.history[k][1], b.history[k][2]};
    contact.tangential_stiffness = b.history[k][3];
    energy = isopack::contact_energy(contact, b.overlap[k]);
  }
  ev_tally_xyz(i, j, atom->nlocal, force->newton_pair, energy, 0.0, b.fx[k], b.fy[k], b.fz[k], b.separation[k][0],
               b.separation[k][1], b.separation[k][2]);
}
