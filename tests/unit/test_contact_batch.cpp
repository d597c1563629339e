// SPDX-License-Identifier: GPL-2.0-only
// The batched, branch-free contact law (contact_batch.h) against the scalar law of contact_law.h:
// the same operations, so the same bits, over random contacts that visit every branch of the law.
#include "contact_batch.h"
#include "contact_law.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace isopack;

namespace {

struct Case {
  Vec delta;
  Grain grain_i, grain_j;
  ContactCoefficients coeff;
  TangentialHistory history;
};

// Random touching pairs: new contacts, loaded ones, unloading (scale-down), sliding, fast spin (the
// exact branch of follow_contact), T along n (all of T lost), no damping.
Case random_case(std::mt19937_64 &rng, int kind)
{
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.5, 1.5);
  Case c;
  const double radius_i = 0.5e-3 * positive(rng), radius_j = 0.5e-3 * positive(rng);
  const double overlap = 1e-6 * positive(rng);
  Vec direction = {unit(rng), unit(rng), unit(rng)};
  direction = (1.0 / norm(direction)) * direction;
  c.delta = (radius_i + radius_j - overlap) * direction;
  auto grain = [&](double radius, double velocity, double spin) {
    const double mass = 2500.0 * 4.0 / 3.0 * M_PI * radius * radius * radius;
    return Grain{{velocity * unit(rng), velocity * unit(rng), velocity * unit(rng)},
                 {spin * unit(rng), spin * unit(rng), spin * unit(rng)}, radius, mass};
  };
  const double spin = kind == 4 ? 1e6 : 10.0;    // kind 4: spin angle ~ 0.05 per step
  c.grain_i = grain(radius_i, 1e-3, spin);
  c.grain_j = grain(radius_j, 1e-3, spin);
  c.coeff = {effective_modulus(70e9, 0.3, 70e9, 0.3), effective_shear_modulus(70e9, 0.3, 70e9, 0.3),
             kind == 3 ? 1e-4 : 0.3, kind == 6 ? 0.0 : 0.5};
  const double stiffness = 8.0 * c.coeff.effective_shear_modulus * std::sqrt(radius_i * radius_j / (radius_i + radius_j) * overlap);
  const Vec random_force = {unit(rng), unit(rng), unit(rng)};
  const Vec along = dot(random_force, direction) * direction;
  Vec tangential = 1e-3 * (random_force - along);
  double previous = stiffness * (kind == 2 ? 1.2 : 0.9);
  if (kind == 0) {
    tangential = {0.0, 0.0, 0.0};
    previous = 0.0;
  }
  if (kind == 5) tangential = 1e-3 * direction;    // along n: all of it is lost
  c.history = {tangential, previous};
  return c;
}

void set_case(ContactBatch &batch, int k, const Case &c)
{
  const double velocity_i[3] = {c.grain_i.velocity.x, c.grain_i.velocity.y, c.grain_i.velocity.z};
  const double velocity_j[3] = {c.grain_j.velocity.x, c.grain_j.velocity.y, c.grain_j.velocity.z};
  const double spin_i[3] = {c.grain_i.spin.x, c.grain_i.spin.y, c.grain_i.spin.z};
  const double spin_j[3] = {c.grain_j.spin.x, c.grain_j.spin.y, c.grain_j.spin.z};
  batch.set_contact(k, c.delta.x, c.delta.y, c.delta.z, velocity_i, velocity_j, spin_i, spin_j, c.grain_i.radius,
                    c.grain_j.radius, c.grain_i.mass, c.grain_j.mass);
  batch.modulus[k] = c.coeff.effective_modulus;
  batch.shear_modulus[k] = c.coeff.effective_shear_modulus;
  batch.friction[k] = c.coeff.friction;
  batch.damping[k] = c.coeff.damping_ratio;
  double history[TangentialHistory::size];
  c.history.store(history);
  batch.load_history(k, history);
}

void expect_equal(double x, double y, double z, const Vec &expected)
{
  EXPECT_EQ(x, expected.x);
  EXPECT_EQ(y, expected.y);
  EXPECT_EQ(z, expected.z);
}

// fast_turns = false leaves out kinds 4 and 5, the contacts that need the exact magnitude factor of
// follow_contact: the batch is then evaluated once, with the series. previous_sliders: as if the
// batch before had that many sliders (which pass caps, batch_kernel). Returns the count of sliders.
int expect_same_as_scalar_law(bool affine, bool rescale, bool coulomb_total, bool uniform = false,
                              bool fast_turns = true, int n = BATCH - 3, int previous_sliders = 0)
{
  std::mt19937_64 rng(42);
  const double dt = 5e-8;
  BatchParameters parameters;
  parameters.dt = dt;
  const double gradient[6] = {1e-2, -2e-2, 3e-2, 1e-3, -1e-3, 2e-3};
  for (int k = 0; k < 6; k++) parameters.gradient[k] = affine ? gradient[k] : 0.0;
  parameters.affine = affine;
  parameters.rescale = rescale;
  parameters.coulomb_total = coulomb_total;
  parameters.uniform_coefficients = uniform;
  parameters.contact_outputs = true;
  LawOptions options;
  options.rescale = rescale;
  options.coulomb_total = coulomb_total;

  static ContactBatch batch;
  Case cases[BATCH];
  for (int k = 0; k < n; k++) {
    const int kind = k % 7;
    Case &c = cases[k] = random_case(rng, fast_turns || (kind != 4 && kind != 5) ? kind : 1);
    if (uniform) {
      // the coefficients of the low-friction kind for all, so that contacts still slide
      c.coeff.friction = 1e-4;
      c.coeff.damping_ratio = 0.5;
      parameters.modulus = c.coeff.effective_modulus;
      parameters.shear_modulus = c.coeff.effective_shear_modulus;
      parameters.friction = c.coeff.friction;
      parameters.damping = c.coeff.damping_ratio;
    }
    set_case(batch, k, c);
    // the kernel must then not read the per-contact arrays
    if (uniform) batch.modulus[k] = batch.shear_modulus[k] = batch.friction[k] = batch.damping[k] = NAN;
  }
  evaluate_batch_kernel(&batch, 0, parameters);    // an empty batch does nothing
  batch.previous_sliders = previous_sliders;
  evaluate_batch_kernel(&batch, n, parameters);

  int sliding = 0, scaled_down = 0;
  for (int k = 0; k < n; k++) {
    Case c = cases[k];
    const double rsq = c.delta.x * c.delta.x + c.delta.y * c.delta.y + c.delta.z * c.delta.z;
    const double distance = std::sqrt(rsq);
    const Vec d = c.delta;
    const Vec affine_velocity = affine
        ? Vec{gradient[0] * d.x + gradient[5] * d.y + gradient[4] * d.z, gradient[1] * d.y + gradient[3] * d.z,
              gradient[2] * d.z}
        : Vec{0.0, 0.0, 0.0};
    const ContactState state = contact_state(d, distance, c.grain_i, c.grain_j, affine_velocity);
    const double previous = c.history.previous_tangential_stiffness;
    const ContactForce force = evaluate_contact(c.coeff, options, state, dt, c.history, true);
    const GrainLoads loads = grain_loads(state, force);
    sliding += force.sliding;
    scaled_down += force.tangential_stiffness < previous;
    SCOPED_TRACE("contact " + std::to_string(k) + " kind " + std::to_string(k % 7));
    expect_equal(batch.history[k][0], batch.history[k][1], batch.history[k][2], c.history.tangential_force);
    EXPECT_EQ(batch.history[k][3], c.history.previous_tangential_stiffness);
    expect_equal(batch.fx[k], batch.fy[k], batch.fz[k], loads.force_on_i);
    expect_equal(batch.tix[k], batch.tiy[k], batch.tiz[k], loads.torque_on_i);
    expect_equal(batch.tjx[k], batch.tjy[k], batch.tjz[k], loads.torque_on_j);
    expect_equal(batch.nx[k], batch.ny[k], batch.nz[k], state.normal);
    EXPECT_EQ(batch.overlap[k], state.overlap);
    EXPECT_EQ(batch.distance[k], distance);
    EXPECT_EQ(batch.contact_radius[k], force.contact_radius);
    EXPECT_EQ(batch.normal_force[k], force.normal_force);
  }
  if (n < 7) return sliding;    // fewer than one contact of each kind
  EXPECT_GT(sliding, 0);
  EXPECT_GT(scaled_down, 0);
  return sliding;
}

}    // namespace

TEST(ContactBatch, EqualsScalarLawUniformCoefficients)
{
  for (int flags = 0; flags < 8; flags++) expect_same_as_scalar_law(flags & 4, flags & 2, flags & 1, true);
}
TEST(ContactBatch, EqualsScalarLawWithoutFastTurns)
{
  for (int flags = 0; flags < 8; flags++) expect_same_as_scalar_law(flags & 4, flags & 2, flags & 1, false, false);
}
// The series-only pass reports the contacts that need the exact factor, and only those.
TEST(ContactBatch, SeriesPassReportsFastTurns)
{
  std::mt19937_64 rng(7);
  BatchParameters parameters{};
  parameters.dt = 5e-8;
  static ContactBatch batch;
  for (int fast_kind : {4, 5, 1}) {
    for (int k = 0; k < BATCH; k++)
      set_case(batch, k, random_case(rng, k % 8 == 3 ? fast_kind : 1));    // 8 chances for a fast spin about n
    unpack_batch(&batch, BATCH);
    const bool reported = batch_kernel<false, true, false, false, false, false>(&batch, BATCH, parameters);
    EXPECT_EQ(reported, fast_kind != 1) << "kind " << fast_kind;
  }
}
TEST(ContactBatch, EqualsScalarLawAllOptions)
{
  for (int flags = 0; flags < 8; flags++) expect_same_as_scalar_law(flags & 4, flags & 2, flags & 1);
}

// The shortest batch (the end of every force evaluation) and a full one (no remainder loop).
TEST(ContactBatch, EqualsScalarLawForOneContactAndAFullBatch)
{
  for (int n : {1, BATCH})
    for (int flags = 0; flags < 8; flags++)
      expect_same_as_scalar_law(flags & 4, flags & 2, flags & 1, false, true, n);
}

// Each value set_contact() and load_history() store lands in the array the kernel reads, the atoms
// come back as given, and store_history() writes the history back in TangentialHistory's order:
// the gather and the scatter, which the comparisons with the scalar law read around.
TEST(ContactBatch, RecordsGoWhereTheKernelReadsThem)
{
  static ContactBatch batch;
  const double v_i[3] = {1, 2, 3}, v_j[3] = {10, 20, 40}, w_i[3] = {4, 5, 6}, w_j[3] = {7, 8, 9};
  const double history[4] = {11, 12, 13, 14};
  const int k = 5;
  batch.set_atoms(k, 123, 456789);
  batch.set_contact(k, 0.5, -0.25, 2.0, v_i, v_j, w_i, w_j, 0.1, 0.2, 0.3, 0.4);
  batch.load_history(k, history);
  unpack_batch(&batch, k + 1);
  EXPECT_EQ(batch.atoms[k][0], 123);
  EXPECT_EQ(batch.atoms[k][1], 456789);
  const double seen[] = {batch.dx[k],  batch.dy[k],  batch.dz[k],  batch.rsq[k], batch.dvx[k], batch.dvy[k],
                         batch.dvz[k], batch.wix[k], batch.wiy[k], batch.wiz[k], batch.wjx[k], batch.wjy[k],
                         batch.wjz[k], batch.ri[k],  batch.rj[k],  batch.mi[k],  batch.mj[k],  batch.tx[k],
                         batch.ty[k],  batch.tz[k],  batch.kprev[k]};
  const double expected[] = {0.5, -0.25, 2.0, 4.3125, -9, -18, -37, 4, 5, 6, 7, 8, 9, 0.1, 0.2, 0.3, 0.4,
                             11, 12, 13, 14};
  for (size_t m = 0; m < sizeof expected / sizeof expected[0]; m++) EXPECT_EQ(seen[m], expected[m]) << "value " << m;
  double back[4] = {0, 0, 0, 0};
  batch.history[k][0] = 21;    // as pack_history() leaves the kernel's T and K_T
  batch.history[k][3] = 24;
  batch.store_history(k, back);
  EXPECT_EQ(back[0], 21);
  EXPECT_EQ(back[1], 12);
  EXPECT_EQ(back[2], 13);
  EXPECT_EQ(back[3], 24);
}

// Without contact_outputs the kernel spares the stores of the normals, overlaps, ... (they are for
// the tallies alone) and the forces and history are the same.
TEST(ContactBatch, ContactOutputsOnlyWhenAsked)
{
  static ContactBatch with, without;
  std::mt19937_64 rng(3);
  for (int k = 0; k < BATCH; k++) {
    const Case c = random_case(rng, k % 7);
    set_case(with, k, c);
    set_case(without, k, c);
    without.nx[k] = without.overlap[k] = without.normal_force[k] = without.contact_radius[k] = -1.0;
  }
  BatchParameters parameters{};
  parameters.dt = 5e-8;
  parameters.rescale = true;
  parameters.contact_outputs = true;
  evaluate_batch_kernel(&with, BATCH, parameters);
  parameters.contact_outputs = false;
  evaluate_batch_kernel(&without, BATCH, parameters);
  for (int k = 0; k < BATCH; k++) {
    SCOPED_TRACE("contact " + std::to_string(k));
    EXPECT_EQ(without.nx[k], -1.0);
    EXPECT_EQ(without.overlap[k], -1.0);
    EXPECT_EQ(without.normal_force[k], -1.0);
    EXPECT_EQ(without.contact_radius[k], -1.0);
    EXPECT_GT(with.overlap[k], 0.0);
    EXPECT_EQ(without.fx[k], with.fx[k]);
    EXPECT_EQ(without.tjz[k], with.tjz[k]);
    for (int m = 0; m < 4; m++) EXPECT_EQ(without.history[k][m], with.history[k][m]);
  }
}

// A batch of n contacts reads and writes its first n entries only: the entries after them, left
// from an earlier (fuller) batch, are not evaluated again.
TEST(ContactBatch, EntriesBeyondTheCountAreLeftAlone)
{
  static ContactBatch batch;
  std::mt19937_64 rng(5);
  for (int k = 0; k < BATCH; k++) set_case(batch, k, random_case(rng, k % 7));
  const int n = 13;
  for (int k = n; k < BATCH; k++) batch.fx[k] = batch.history[k][0] = batch.kprev[k] = -7.0;
  BatchParameters parameters{};
  parameters.dt = 5e-8;
  parameters.contact_outputs = true;
  evaluate_batch_kernel(&batch, n, parameters);
  for (int k = 0; k < BATCH; k++) {
    SCOPED_TRACE("contact " + std::to_string(k));
    if (k < n) {
      EXPECT_NE(batch.fx[k], -7.0);
      EXPECT_GT(batch.kprev[k], 0.0);
    } else {
      EXPECT_EQ(batch.fx[k], -7.0);
      EXPECT_EQ(batch.history[k][0], -7.0);
      EXPECT_EQ(batch.kprev[k], -7.0);
    }
  }
}

// The three ways of the Coulomb cap (batch_kernel): a batch with few sliders (evaluated uncapped, then
// its sliders again, capped, one by one), one with many (evaluated again, capped), and one after a
// batch with many (capped at once): the scalar law's bits in each.
TEST(ContactBatch, EqualsScalarLawWhicheverPassCaps)
{
  for (int previous : {0, FEW_SLIDERS + 1}) {
    for (int flags = 0; flags < 8; flags++) {
      for (int n : {4, 6}) {    // kinds 0-3, then 4 and 5 too, which need the exact factor of follow_contact
        const int few = expect_same_as_scalar_law(flags & 4, flags & 2, flags & 1, false, true, n, previous);
        EXPECT_GE(few, 1);
        EXPECT_LE(few, FEW_SLIDERS);
      }
      EXPECT_GT(expect_same_as_scalar_law(flags & 4, flags & 2, flags & 1, false, true, BATCH, previous), FEW_SLIDERS);
    }
  }
}

// Grains of one radius and one mass (the paper's beads): the gather stores no radii and masses
// (set_contact_uniform()) and the kernel reads the batch's constants, with the bits of the general
// records. The same batch then takes polydisperse grains, and uniform ones again: the constants are
// filled again after the general records overwrote them.
TEST(ContactBatch, UniformGrainsGiveTheBitsOfTheGeneralRecords)
{
  static ContactBatch general, uniform, polydisperse;
  const double radius = 0.5e-3, mass = 2500.0 * 4.0 / 3.0 * M_PI * radius * radius * radius;
  std::mt19937_64 rng(11);
  Case cases[BATCH], poly_cases[BATCH];
  for (int k = 0; k < BATCH; k++) {
    Case &c = cases[k] = random_case(rng, k % 7);
    const double distance = norm(c.delta);
    const double overlap = c.grain_i.radius + c.grain_j.radius - distance;
    c.delta = ((2.0 * radius - overlap) / distance) * c.delta;
    c.grain_i.radius = c.grain_j.radius = radius;
    c.grain_i.mass = c.grain_j.mass = mass;
    poly_cases[k] = random_case(rng, k % 7);
  }
  auto set_uniform_records = [&](ContactBatch &batch) {
    for (int k = 0; k < BATCH; k++) {
      const Case &c = cases[k];
      set_case(batch, k, c);    // the general records too, then made unreadable
      const double v_i[3] = {c.grain_i.velocity.x, c.grain_i.velocity.y, c.grain_i.velocity.z};
      const double v_j[3] = {c.grain_j.velocity.x, c.grain_j.velocity.y, c.grain_j.velocity.z};
      const double w_i[3] = {c.grain_i.spin.x, c.grain_i.spin.y, c.grain_i.spin.z};
      const double w_j[3] = {c.grain_j.spin.x, c.grain_j.spin.y, c.grain_j.spin.z};
      for (int m = 0; m < 4; m++) batch.velocity_mass[k][m] = batch.grain_i[k][m] = batch.grain_j[k][m] = NAN;
      batch.set_contact_uniform(k, c.delta.x, c.delta.y, c.delta.z, v_i, v_j, w_i, w_j);
    }
  };
  BatchParameters parameters{};
  parameters.dt = 5e-8;
  parameters.rescale = true;
  parameters.contact_outputs = true;
  for (int k = 0; k < BATCH; k++) set_case(general, k, cases[k]);
  evaluate_batch_kernel(&general, BATCH, parameters);
  for (int k = 0; k < BATCH; k++) set_case(polydisperse, k, poly_cases[k]);
  evaluate_batch_kernel(&polydisperse, BATCH, parameters);

  BatchParameters uniform_parameters = parameters;
  uniform_parameters.uniform_grains = true;
  uniform_parameters.radius = radius;
  uniform_parameters.mass = mass;
  auto expect_same = [&](const ContactBatch &seen, const ContactBatch &expected, const char *what) {
    for (int k = 0; k < BATCH; k++) {
      SCOPED_TRACE(std::string(what) + ", contact " + std::to_string(k));
      const double values[] = {seen.fx[k],  seen.fy[k],  seen.fz[k],  seen.tix[k], seen.tiy[k], seen.tiz[k],
                               seen.tjx[k], seen.tjy[k], seen.tjz[k], seen.overlap[k], seen.normal_force[k],
                               seen.contact_radius[k]};
      const double wanted[] = {expected.fx[k],  expected.fy[k],  expected.fz[k],  expected.tix[k],
                               expected.tiy[k], expected.tiz[k], expected.tjx[k], expected.tjy[k],
                               expected.tjz[k], expected.overlap[k], expected.normal_force[k],
                               expected.contact_radius[k]};
      for (int m = 0; m < 12; m++) EXPECT_EQ(values[m], wanted[m]) << "value " << m;
      for (int m = 0; m < 4; m++) EXPECT_EQ(seen.history[k][m], expected.history[k][m]);
    }
  };
  set_uniform_records(uniform);
  evaluate_batch_kernel(&uniform, BATCH, uniform_parameters);
  expect_same(uniform, general, "uniform");
  EXPECT_EQ(uniform.ri[BATCH - 1], radius);
  EXPECT_EQ(uniform.mj[0], mass);

  for (int k = 0; k < BATCH; k++) set_case(uniform, k, poly_cases[k]);
  evaluate_batch_kernel(&uniform, BATCH, parameters);
  expect_same(uniform, polydisperse, "polydisperse after uniform");

  set_uniform_records(uniform);
  evaluate_batch_kernel(&uniform, BATCH, uniform_parameters);
  expect_same(uniform, general, "uniform again");
}
