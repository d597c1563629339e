// Batched form of the contact law of contact_law.h, for the inner loop of gran/hertz/mindlin.
//
// The pair style gathers the touching pairs into a ContactBatch (records of values, which
// unpack_batch() turns into arrays) and calls evaluate_batch_kernel(): batch_kernel() is a
// branch-free loop (selects instead of ifs) that the compiler vectorises. It does
// what contact_state(), evaluate_contact() (advance == true, no dissipation tally) and grain_loads()
// do, with the same floating-point operations in the same order: without FMA contraction the results
// are bitwise those of the scalar law (tests/unit/test_contact_batch.cpp). A change to the law in
// contact_law.h must be made here too.
//
// Pure and header-only, no LAMMPS dependency.
#ifndef ISOPACK_CONTACT_BATCH_H
#define ISOPACK_CONTACT_BATCH_H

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
  // bookkeeping
  int atoms[BATCH][2];    // i, j (written with one 8-byte store)
  double *history_location[BATCH];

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

inline __attribute__((always_inline)) void unpack_batch(ContactBatch *__restrict b, int n)
{
#pragma omp simd
  for (int k = 0; k < n; k++) {
    const double delx = b->separation[k][0], dely = b->separation[k][1], delz = b->separation[k][2];
    b->dx[k] = delx;
    b->dy[k] = dely;
    b->dz[k] = delz;
    b->rsq[k] = delx * delx + dely * dely + delz * delz;    // as the pair style's distance test
    b->dvz[k] = b->separation[k][3];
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
// what the law uses for |e| < 1e-3 (all but fast-spinning or turning contacts); the return value
// says whether some contact needed the exact factor (then the batch is evaluated again, with it).
// That spares a square root and a division per contact.
template <bool affine, bool rescale, bool coulomb_total, bool uniform, bool outputs, bool exact_scale>
inline __attribute__((always_inline)) bool batch_kernel(ContactBatch *__restrict b, int n,
                                                        const BatchParameters &p)
{
  const double dt = p.dt;
  const double g0 = p.gradient[0], g1 = p.gradient[1], g2 = p.gradient[2], g3 = p.gradient[3],
               g4 = p.gradient[4], g5 = p.gradient[5];
  int needs_exact_scale = 0;
#pragma omp simd reduction(| : needs_exact_scale)
  for (int k = 0; k < n; k++) {
    const double delx = b->dx[k], dely = b->dy[k], delz = b->dz[k];
    const double radius_i = b->ri[k], radius_j = b->rj[k], mass_i = b->mi[k], mass_j = b->mj[k];
    const double wix = b->wix[k], wiy = b->wiy[k], wiz = b->wiz[k];
    const double wjx = b->wjx[k], wjy = b->wjy[k], wjz = b->wjz[k];
    // contact_state()
    const double distance = std::sqrt(b->rsq[k]);
    const double radius_sum = radius_i + radius_j;
    const double mass_sum = mass_i + mass_j;
    const double inverse = 1.0 / (distance * radius_sum * mass_sum);
    const double overlap = radius_sum - distance;
    const double nfac = radius_sum * mass_sum * inverse;
    const double nx = nfac * delx, ny = nfac * dely, nz = nfac * delz;
    const double effective_radius = radius_i * radius_j * distance * mass_sum * inverse;
    const double effective_mass = mass_i * mass_j * distance * radius_sum * inverse;
    const double lever_i = radius_i - 0.5 * overlap;
    const double lever_j = radius_j - 0.5 * overlap;
    const double lsx = lever_i * wix + lever_j * wjx;
    const double lsy = lever_i * wiy + lever_j * wjy;
    const double lsz = lever_i * wiz + lever_j * wjz;
    const double ax = affine ? g0 * delx + g5 * dely + g4 * delz : 0.0;
    const double ay = affine ? g1 * dely + g3 * delz : 0.0;
    const double az = affine ? g2 * delz : 0.0;
    const double rvx = (b->dvx[k] + ax) - (lsy * nz - lsz * ny);
    const double rvy = (b->dvy[k] + ay) - (lsz * nx - lsx * nz);
    const double rvz = (b->dvz[k] + az) - (lsx * ny - lsy * nx);
    const double normal_spin = 0.5 * ((wix + wjx) * nx + (wiy + wjy) * ny + (wiz + wjz) * nz);

    // evaluate_contact()
    const double root_overlap_radius = std::sqrt(effective_radius * overlap);
    const double modulus = uniform ? p.modulus : b->modulus[k];
    const double normal_force = (4.0 / 3.0) * modulus * root_overlap_radius * overlap;
    const double normal_stiffness = 2.0 * modulus * root_overlap_radius;
    const double tangential_stiffness = 8.0 * (uniform ? p.shear_modulus : b->shear_modulus[k]) * root_overlap_radius;
    const double normal_velocity = rvx * nx + rvy * ny + rvz * nz;
    const double zeta = uniform ? p.damping : b->damping[k];
    const double viscous_root = std::sqrt(effective_mass * normal_stiffness);
    const double viscous_force = zeta > 0.0 ? -2.0 * zeta * viscous_root * normal_velocity : 0.0;

    // follow_contact(T, n, dt * normal_spin)
    const double t0x = b->tx[k], t0y = b->ty[k], t0z = b->tz[k];
    const double spin_angle = dt * normal_spin;
    const double magnitude_sq = t0x * t0x + t0y * t0y + t0z * t0z;
    const double along_normal = t0x * nx + t0y * ny + t0z * nz;
    const double px = t0x - along_normal * nx, py = t0y - along_normal * ny, pz = t0z - along_normal * nz;
    const double ux = px + spin_angle * (ny * pz - nz * py);
    const double uy = py + spin_angle * (nz * px - nx * pz);
    const double uz = pz + spin_angle * (nx * py - ny * px);
    const bool zero = magnitude_sq == 0.0;
    const double lost = along_normal * along_normal / (zero ? 1.0 : magnitude_sq);
    const double angle_sq = spin_angle * spin_angle;
    const double e = angle_sq - lost - lost * angle_sq;
    const double series = 1.0 - e * (0.5 - e * (0.375 - 0.3125 * e));
    const bool small = std::fabs(e) < 1e-3;
    const double scale = exact_scale ? (small ? series : 1.0 / std::sqrt(1.0 + e)) : series;
    needs_exact_scale |= !small;
    const bool gone = lost >= 1.0;
    double t1x = zero ? t0x : (gone ? 0.0 : scale * ux);
    double t1y = zero ? t0y : (gone ? 0.0 : scale * uy);
    double t1z = zero ? t0z : (gone ? 0.0 : scale * uz);

    // scale-down on unloading, then the elastic increment
    const double previous_stiffness = b->kprev[k];
    const double ratio = tangential_stiffness / previous_stiffness;
    const bool unloading = rescale && tangential_stiffness < previous_stiffness;
    t1x = unloading ? ratio * t1x : t1x;
    t1y = unloading ? ratio * t1y : t1y;
    t1z = unloading ? ratio * t1z : t1z;
    const double tvx = rvx - normal_velocity * nx;
    const double tvy = rvy - normal_velocity * ny;
    const double tvz = rvz - normal_velocity * nz;
    const double increment = tangential_stiffness * dt;
    t1x = t1x - increment * tvx;
    t1y = t1y - increment * tvy;
    t1z = t1z - increment * tvz;

    // Coulomb
    const double load = coulomb_total ? normal_force + viscous_force : normal_force;
    const double limit = (uniform ? p.friction : b->friction[k]) * (load > 0.0 ? load : 0.0);
    const double tsq = t1x * t1x + t1y * t1y + t1z * t1z;
    const bool sliding = tsq > limit * limit;
    const double cut = limit / std::sqrt(tsq);
    t1x = sliding ? cut * t1x : t1x;
    t1y = sliding ? cut * t1y : t1y;
    t1z = sliding ? cut * t1z : t1z;
    b->tx[k] = t1x;
    b->ty[k] = t1y;
    b->tz[k] = t1z;
    b->kprev[k] = tangential_stiffness;

    // grain_loads()
    const double cx = ny * t1z - nz * t1y, cy = nz * t1x - nx * t1z, cz = nx * t1y - ny * t1x;
    const double total_normal = normal_force + viscous_force;
    b->fx[k] = total_normal * nx + t1x;
    b->fy[k] = total_normal * ny + t1y;
    b->fz[k] = total_normal * nz + t1z;
    const double li = -lever_i, lj = -lever_j;
    b->tix[k] = li * cx;
    b->tiy[k] = li * cy;
    b->tiz[k] = li * cz;
    b->tjx[k] = lj * cx;
    b->tjy[k] = lj * cy;
    b->tjz[k] = lj * cz;
    if (outputs) {
      b->nx[k] = nx;
      b->ny[k] = ny;
      b->nz[k] = nz;
      b->overlap[k] = overlap;
      b->distance[k] = distance;
      b->contact_radius[k] = root_overlap_radius;
      b->normal_force[k] = normal_force;
    }
  }
  return needs_exact_scale != 0;
}

template <bool affine, bool rescale, bool coulomb_total, bool uniform, bool outputs>
inline __attribute__((always_inline)) void batch_kernel(ContactBatch *__restrict b, int n,
                                                        const BatchParameters &p)
{
  if (!batch_kernel<affine, rescale, coulomb_total, uniform, outputs, false>(b, n, p)) return;
  unpack_history(b, n);    // the history arrays are in and out
  batch_kernel<affine, rescale, coulomb_total, uniform, outputs, true>(b, n, p);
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
  unpack_batch(b, n);
  evaluate_law(b, n, p);
  pack_history(b, n);
}

}    // namespace isopack

#endif
