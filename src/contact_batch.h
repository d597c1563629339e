// SPDX-License-Identifier: GPL-2.0-only
// Batched evaluation of the contact law of contact_law.h, for the inner loop of gran/hertz/mindlin.
//
// The pair style gathers the touching pairs into a ContactBatch (records of values, which
// unpack_batch(), or unpack_batch_uniform() for grains of one radius and one mass, turns into
// arrays) and calls evaluate_batch_kernel(): batch_kernel() is a loop over
// the batch that calls the law's stages (contact_law.h: select-based, no early returns), which the
// compiler inlines and vectorises. The law itself is not written here: this file is the data layout
// and the choice of instantiation. The scalar path calls the same stages in the same order, so
// without FMA contraction both give the same bits (tests/unit/test_contact_batch.cpp).
//
// Pure and header-only, no LAMMPS dependency.
#ifndef ISOPACK_CONTACT_BATCH_H
#define ISOPACK_CONTACT_BATCH_H

#include "contact_law.h"

#include <cmath>
#include <cstring>

namespace isopack {

constexpr int BATCH = 64;    // contacts per batch

// 16-byte moves (GCC/Clang vector extension; memcpy, so no alignment is assumed). The gather of
// the touching pairs is bound by its stores: it writes pairs of values, half as many stores.
typedef double DoublePair __attribute__((vector_size(16)));
inline DoublePair load_pair(const double *from)
{
  DoublePair pair;
  std::memcpy(&pair, from, sizeof pair);
  return pair;
}
inline void store_pair(double *to, DoublePair pair)
{
  std::memcpy(to, &pair, sizeof pair);
}

struct alignas(64) ContactBatch {
  // in: records of four values, each written with two 16-byte stores (unpack_batch() de-interleaves
  // them); 20 values in 10 stores
  double separation[BATCH][4];       // x_i - x_j, then the z component of v_i - v_j
  double velocity_mass[BATCH][4];    // x and y components of v_i - v_j, m_i, m_j
  double grain_i[BATCH][4];          // omega_i, R_i
  double grain_j[BATCH][4];          // omega_j, R_j
  double modulus[BATCH], shear_modulus[BATCH], friction[BATCH], damping[BATCH];
  // in and out: the history, laid out as TangentialHistory stores it (T, previous K_T)
  double history[BATCH][4];
  // the law's loop reads and writes whole arrays: unpack_batch() and pack_history() convert
  double dx[BATCH], dy[BATCH], dz[BATCH], rsq[BATCH];
  double ri[BATCH], rj[BATCH], mi[BATCH], mj[BATCH];
  double dvx[BATCH], dvy[BATCH], dvz[BATCH];
  double wix[BATCH], wiy[BATCH], wiz[BATCH], wjx[BATCH], wjy[BATCH], wjz[BATCH];
  double tx[BATCH], ty[BATCH], tz[BATCH], kprev[BATCH];
  // out
  double fx[BATCH], fy[BATCH], fz[BATCH];
  double tix[BATCH], tiy[BATCH], tiz[BATCH], tjx[BATCH], tjy[BATCH], tjz[BATCH];
  // only with BatchParameters::contact_outputs
  double nx[BATCH], ny[BATCH], nz[BATCH], overlap[BATCH], distance[BATCH], contact_radius[BATCH],
      normal_force[BATCH];
  // grains of one radius and one mass (BatchParameters::uniform_grains): ri, rj, mi, mj hold the
  // batch's constants (set_uniform_grains()), and a contact is its separation record and this one,
  // 12 values in 6 stores: x and y of v_i - v_j, omega_i, omega_j
  double motion[BATCH][8];
  double uniform_radius = NAN, uniform_mass = NAN;    // what ri, rj, mi, mj hold (NaN: per contact)
  // bookkeeping
  int atoms[BATCH][2];    // i, j (written with one 8-byte store)
  double *history_location[BATCH];
  // the Coulomb cap (batch_kernel): the contacts over the limit in an uncapped pass, and how many
  // slid in the batch before (which pass the next batch starts with; no effect on the results)
  int slides[BATCH];
  int previous_sliders = 0;

  void set_atoms(int k, int i, int j)
  {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    atoms[k][0] = i;
    atoms[k][1] = j;
#else
    // i in the low half, atoms[k][0] on a little-endian CPU (composed in a register; copying an int[2]
    // with memcpy measured 3 % slower)
    const unsigned long long both =
        static_cast<unsigned int>(i) | static_cast<unsigned long long>(static_cast<unsigned int>(j)) << 32;
    std::memcpy(atoms[k], &both, sizeof both);
#endif
  }

  // delta = x_i - x_j; v, omega: the three components of each grain
  void set_contact(int k, double dx, double dy, double dz, const double *v_i, const double *v_j,
                   const double *omega_i, const double *omega_j, double radius_i, double radius_j,
                   double mass_i, double mass_j)
  {
    store_pair(&separation[k][0], DoublePair{dx, dy});
    store_pair(&separation[k][2], DoublePair{dz, v_i[2] - v_j[2]});
    store_pair(&velocity_mass[k][0], load_pair(v_i) - load_pair(v_j));
    store_pair(&velocity_mass[k][2], DoublePair{mass_i, mass_j});
    store_pair(&grain_i[k][0], load_pair(omega_i));
    store_pair(&grain_i[k][2], DoublePair{omega_i[2], radius_i});
    store_pair(&grain_j[k][0], load_pair(omega_j));
    store_pair(&grain_j[k][2], DoublePair{omega_j[2], radius_j});
  }
  // set_contact() for uniform grains: no radii, no masses
  void set_contact_uniform(int k, double dx, double dy, double dz, const double *v_i, const double *v_j,
                           const double *omega_i, const double *omega_j)
  {
    store_pair(&separation[k][0], DoublePair{dx, dy});
    store_pair(&separation[k][2], DoublePair{dz, v_i[2] - v_j[2]});
    store_pair(&motion[k][0], load_pair(v_i) - load_pair(v_j));
    store_pair(&motion[k][2], load_pair(omega_i));
    store_pair(&motion[k][4], DoublePair{omega_i[2], omega_j[0]});
    store_pair(&motion[k][6], load_pair(omega_j + 1));
  }
  void set_uniform_grains(double radius, double mass)
  {
    if (radius == uniform_radius && mass == uniform_mass) return;
    for (int k = 0; k < BATCH; k++) {
      ri[k] = rj[k] = radius;
      mi[k] = mj[k] = mass;
    }
    uniform_radius = radius;
    uniform_mass = mass;
  }
  void load_history(int k, const double *from)
  {
    store_pair(&history[k][0], load_pair(from));
    store_pair(&history[k][2], load_pair(from + 2));
  }
  void store_history(int k, double *to) const
  {
    store_pair(to, load_pair(&history[k][0]));
    store_pair(to + 2, load_pair(&history[k][2]));
  }
};

struct BatchParameters {
  double dt;
  double gradient[6];
  bool affine, rescale, coulomb_total;
  // One set of coefficients for every contact (one type, or all type pairs alike): the kernel takes
  // these instead of the per-contact arrays, which the gather then need not fill.
  bool uniform_coefficients;
  double modulus, shear_modulus, friction, damping;
  // Every grain of one radius and one mass (the paper's beads): the kernel reads them from the batch's
  // arrays, filled once, and the gather stores no radii and masses (set_contact_uniform()).
  bool uniform_grains = false;
  double radius = 0.0, mass = 0.0;
  // The normal, overlap, ... of each contact are for the tallies (energy, stiffness sums) alone: a
  // step without them spares the stores.
  bool contact_outputs;
};

// Records to arrays and back: loops of loads, permutations and whole-vector stores.
inline __attribute__((always_inline)) void unpack_history(ContactBatch *__restrict b, int n)
{
#pragma omp simd
  for (int k = 0; k < n; k++) {
    b->tx[k] = b->history[k][0];
    b->ty[k] = b->history[k][1];
    b->tz[k] = b->history[k][2];
    b->kprev[k] = b->history[k][3];
  }
}

// The separation record of contact k, which both layouts share (x_i - x_j, then v_i - v_j along z).
inline __attribute__((always_inline)) void unpack_separation(ContactBatch *__restrict b, int k)
{
  const double delx = b->separation[k][0], dely = b->separation[k][1], delz = b->separation[k][2];
  b->dx[k] = delx;
  b->dy[k] = dely;
  b->dz[k] = delz;
  b->rsq[k] = delx * delx + dely * dely + delz * delz;    // as the pair style's distance test
  b->dvz[k] = b->separation[k][3];
}

inline __attribute__((always_inline)) void unpack_batch(ContactBatch *__restrict b, int n)
{
#pragma omp simd
  for (int k = 0; k < n; k++) {
    unpack_separation(b, k);
    b->dvx[k] = b->velocity_mass[k][0];
    b->dvy[k] = b->velocity_mass[k][1];
    b->mi[k] = b->velocity_mass[k][2];
    b->mj[k] = b->velocity_mass[k][3];
    b->wix[k] = b->grain_i[k][0];
    b->wiy[k] = b->grain_i[k][1];
    b->wiz[k] = b->grain_i[k][2];
    b->ri[k] = b->grain_i[k][3];
    b->wjx[k] = b->grain_j[k][0];
    b->wjy[k] = b->grain_j[k][1];
    b->wjz[k] = b->grain_j[k][2];
    b->rj[k] = b->grain_j[k][3];
  }
  b->uniform_radius = b->uniform_mass = NAN;
  unpack_history(b, n);
}

inline __attribute__((always_inline)) void unpack_batch_uniform(ContactBatch *__restrict b, int n)
{
#pragma omp simd
  for (int k = 0; k < n; k++) {
    unpack_separation(b, k);
    b->dvx[k] = b->motion[k][0];
    b->dvy[k] = b->motion[k][1];
    b->wix[k] = b->motion[k][2];
    b->wiy[k] = b->motion[k][3];
    b->wiz[k] = b->motion[k][4];
    b->wjx[k] = b->motion[k][5];
    b->wjy[k] = b->motion[k][6];
    b->wjz[k] = b->motion[k][7];
  }
  unpack_history(b, n);
}

inline __attribute__((always_inline)) void pack_history(ContactBatch *__restrict b, int n)
{
#pragma omp simd
  for (int k = 0; k < n; k++) {
    b->history[k][0] = b->tx[k];
    b->history[k][1] = b->ty[k];
    b->history[k][2] = b->tz[k];
    b->history[k][3] = b->kprev[k];
  }
}

// The options are template parameters: the vectoriser does not take a select on a loop invariant.
// Without exact_scale, follow_contact's magnitude factor is its series for every contact, which is
// what the law uses for |e| < 1e-3 (all but fast-spinning or turning contacts); needs_exact_scale
// says whether some contact needed the exact factor (then the batch is evaluated again, with it).
// Without capped, the Coulomb cap is only tested: T is left as it is, the contacts over the limit are
// flagged in `slides` and counted in `sliders`, and they must be evaluated again, capped
// (batch_kernel below). Each spares a square root and a division per contact.
template <bool affine, bool rescale, bool coulomb_total, bool uniform, bool outputs, bool exact_scale, bool capped>
inline __attribute__((always_inline)) void evaluate_contact(ContactBatch *__restrict b, int k,
                                                            const BatchParameters &p, const double *gradient,
                                                            int &needs_exact_scale, int &sliders)
{
  const double dt = p.dt;
  const Vec delta = {b->dx[k], b->dy[k], b->dz[k]};
  const Vec spin_i = {b->wix[k], b->wiy[k], b->wiz[k]};
  const Vec spin_j = {b->wjx[k], b->wjy[k], b->wjz[k]};
  const double distance = std::sqrt(b->rsq[k]);
  const PairGeometry g = pair_geometry(delta, distance, b->ri[k], b->rj[k], b->mi[k], b->mj[k]);
  const Vec affine_part = affine ? affine_velocity(gradient, delta) : Vec{0.0, 0.0, 0.0};
  const Vec relative_velocity =
      contact_point_velocity({b->dvx[k], b->dvy[k], b->dvz[k]}, affine_part, g, spin_i, spin_j);

  const ContactInput in = {uniform ? p.modulus : b->modulus[k],
                           uniform ? p.shear_modulus : b->shear_modulus[k],
                           g.effective_radius,
                           g.overlap,
                           uniform ? p.damping : b->damping[k],
                           g.effective_mass,
                           relative_velocity,
                           g.normal,
                           dt * normal_spin(spin_i, spin_j, g.normal),
                           {b->tx[k], b->ty[k], b->tz[k]},
                           b->kprev[k],
                           uniform ? p.friction : b->friction[k],
                           dt};
  const ContactStages s =
      contact_stages<exact_scale, true, capped>(in, rescale, coulomb_total, needs_exact_scale);
  const HertzMindlin &elastic = s.elastic;
  const double viscous = s.viscous;
  const Vec tangential = s.tangential;
  const bool sliding = s.sliding;
  if (!capped) b->slides[k] = sliding;
  sliders += sliding;
  b->tx[k] = tangential.x;
  b->ty[k] = tangential.y;
  b->tz[k] = tangential.z;
  b->kprev[k] = elastic.tangential_stiffness;

  const GrainLoads loads = pair_loads(g.normal, elastic.normal_force + viscous, tangential, g.lever_i, g.lever_j);
  b->fx[k] = loads.force_on_i.x;
  b->fy[k] = loads.force_on_i.y;
  b->fz[k] = loads.force_on_i.z;
  b->tix[k] = loads.torque_on_i.x;
  b->tiy[k] = loads.torque_on_i.y;
  b->tiz[k] = loads.torque_on_i.z;
  b->tjx[k] = loads.torque_on_j.x;
  b->tjy[k] = loads.torque_on_j.y;
  b->tjz[k] = loads.torque_on_j.z;
  if (outputs) {
    b->nx[k] = g.normal.x;
    b->ny[k] = g.normal.y;
    b->nz[k] = g.normal.z;
    b->overlap[k] = g.overlap;
    b->distance[k] = distance;
    b->contact_radius[k] = elastic.contact_radius;
    b->normal_force[k] = elastic.normal_force;
  }
}

// One pass of the law over the batch; returns whether some contact needed the exact factor.
template <bool affine, bool rescale, bool coulomb_total, bool uniform, bool outputs, bool exact_scale,
          bool capped = true>
inline __attribute__((always_inline)) bool batch_kernel(ContactBatch *__restrict b, int n,
                                                        const BatchParameters &p, int &sliders)
{
  const double gradient[6] = {p.gradient[0], p.gradient[1], p.gradient[2], p.gradient[3], p.gradient[4], p.gradient[5]};
  // locals, not the references: the compiler must see that the batch's stores do not change them
  BatchParameters constants = p;
  int needs_exact_scale = 0, batch_sliders = 0;
  // No `#pragma omp simd` on this loop: it is applied before inlining and gives the stages' struct
  // results (returned through their address) one array slot per lane, which GCC then does not
  // vectorise. After inlining the loop is plain arithmetic and selects, which GCC's vectoriser takes
  // as it is (SSE2, AVX2 and AVX-512 clones: -fopt-info-vec; speed in bench/README.md).
  for (int k = 0; k < n; k++)
    evaluate_contact<affine, rescale, coulomb_total, uniform, outputs, exact_scale, capped>(
        b, k, constants, gradient, needs_exact_scale, batch_sliders);
  sliders += batch_sliders;
  return needs_exact_scale != 0;
}

template <bool affine, bool rescale, bool coulomb_total, bool uniform, bool outputs, bool exact_scale>
inline __attribute__((always_inline)) bool batch_kernel(ContactBatch *__restrict b, int n,
                                                        const BatchParameters &p)
{
  int sliders = 0;
  return batch_kernel<affine, rescale, coulomb_total, uniform, outputs, exact_scale>(b, n, p, sliders);
}

// The series pass, then the exact one if some contact needs it; returns the count of sliders.
template <bool affine, bool rescale, bool coulomb_total, bool uniform, bool outputs, bool capped>
inline __attribute__((always_inline)) int scaled_passes(ContactBatch *__restrict b, int n, const BatchParameters &p,
                                                        bool &exact_scale)
{
  int sliders = 0;
  exact_scale = batch_kernel<affine, rescale, coulomb_total, uniform, outputs, false, capped>(b, n, p, sliders);
  if (!exact_scale) return sliders;
  unpack_history(b, n);    // the history arrays are in and out
  sliders = 0;
  batch_kernel<affine, rescale, coulomb_total, uniform, outputs, true, capped>(b, n, p, sliders);
  return sliders;
}

// The contacts flagged over the limit by an uncapped pass, evaluated again one by one, capped.
template <bool affine, bool rescale, bool coulomb_total, bool uniform, bool outputs>
inline __attribute__((always_inline)) void cap_sliders(ContactBatch *__restrict b, int n, const BatchParameters &p,
                                                       bool exact_scale)
{
  const double gradient[6] = {p.gradient[0], p.gradient[1], p.gradient[2], p.gradient[3], p.gradient[4], p.gradient[5]};
  int needs_exact_scale = 0, sliders = 0;
  for (int k = 0; k < n; k++) {
    if (!b->slides[k]) continue;
    b->tx[k] = b->history[k][0];    // the history arrays are in and out
    b->ty[k] = b->history[k][1];
    b->tz[k] = b->history[k][2];
    b->kprev[k] = b->history[k][3];
    if (exact_scale)
      evaluate_contact<affine, rescale, coulomb_total, uniform, outputs, true, true>(b, k, p, gradient,
                                                                                     needs_exact_scale, sliders);
    else
      evaluate_contact<affine, rescale, coulomb_total, uniform, outputs, false, true>(b, k, p, gradient,
                                                                                      needs_exact_scale, sliders);
  }
}

// The Coulomb cap only where it is needed. In a packing near equilibrium few contacts slide: the
// batch is evaluated uncapped, then its few sliders again, capped, one by one. Where many slide
// (more than FEW_SLIDERS in the batch), the whole batch is evaluated again capped, and the next batch
// is capped at once, until one has few sliders again. Every path gives the same bits.
constexpr int FEW_SLIDERS = 2;
template <bool affine, bool rescale, bool coulomb_total, bool uniform, bool outputs>
inline __attribute__((always_inline)) void batch_kernel(ContactBatch *__restrict b, int n,
                                                        const BatchParameters &p)
{
  bool exact_scale;
  if (b->previous_sliders <= FEW_SLIDERS) {
    const int sliders = scaled_passes<affine, rescale, coulomb_total, uniform, outputs, false>(b, n, p, exact_scale);
    b->previous_sliders = sliders;
    if (sliders == 0) return;
    if (sliders <= FEW_SLIDERS) return cap_sliders<affine, rescale, coulomb_total, uniform, outputs>(b, n, p, exact_scale);
    unpack_history(b, n);
  }
  b->previous_sliders = scaled_passes<affine, rescale, coulomb_total, uniform, outputs, true>(b, n, p, exact_scale);
}

template <bool affine, bool rescale, bool coulomb_total>
inline __attribute__((always_inline)) void batch_kernel(ContactBatch *__restrict b, int n,
                                                        const BatchParameters &p)
{
  if (p.uniform_coefficients) {
    if (p.contact_outputs) batch_kernel<affine, rescale, coulomb_total, true, true>(b, n, p);
    else batch_kernel<affine, rescale, coulomb_total, true, false>(b, n, p);
  } else {
    if (p.contact_outputs) batch_kernel<affine, rescale, coulomb_total, false, true>(b, n, p);
    else batch_kernel<affine, rescale, coulomb_total, false, false>(b, n, p);
  }
}

// The run-time options select one of the instantiations.
inline __attribute__((always_inline)) void evaluate_law(ContactBatch *__restrict b, int n, const BatchParameters &p)
{
  const int variant = (p.affine ? 4 : 0) + (p.rescale ? 2 : 0) + (p.coulomb_total ? 1 : 0);
  switch (variant) {
    case 0: batch_kernel<false, false, false>(b, n, p); break;
    case 1: batch_kernel<false, false, true>(b, n, p); break;
    case 2: batch_kernel<false, true, false>(b, n, p); break;
    case 3: batch_kernel<false, true, true>(b, n, p); break;
    case 4: batch_kernel<true, false, false>(b, n, p); break;
    case 5: batch_kernel<true, false, true>(b, n, p); break;
    case 6: batch_kernel<true, true, false>(b, n, p); break;
    default: batch_kernel<true, true, true>(b, n, p); break;
  }
}

// Inlined, so that each target clone of the caller gets its own vectorised copies.
inline __attribute__((always_inline)) void evaluate_batch_kernel(ContactBatch *__restrict b, int n,
                                                                 const BatchParameters &p)
{
  if (p.uniform_grains) {
    b->set_uniform_grains(p.radius, p.mass);
    unpack_batch_uniform(b, n);
  } else {
    unpack_batch(b, n);
  }
  evaluate_law(b, n, p);
  pack_history(b, n);
}

}    // namespace isopack

#endif
