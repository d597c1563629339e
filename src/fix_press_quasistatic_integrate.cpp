// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md), `integrate yes`: the fix is the
   grains' integrator, fix nve/sphere's velocity-Verlet step with its very arithmetic
   (sphere_verlet.h), where the fix stands in the fix list. Where no other fix acts in between, the
   first half step shares its pass over the atoms with the remap into the new cell, and the second
   half kick with the end-of-step sums (step_grain_sums.h): each value computed by the same operations
   in the same order, so the bits are those of fix nve/sphere followed by the fix's own passes.
------------------------------------------------------------------------- */

#include "fix_press_quasistatic.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

// Fixes whose end_of_step reads the atoms and changes none of x, v, omega, f, torque, radius, mass:
// the sums of the second half kick's pass stay those of the end of the step.
bool leaves_atoms_at_end_of_step(const Fix *fix)
{
  for (const char *style : {"halt", "print", "ave/time", "relax/quasistatic", "checkpoint"})
    if (strcmp(fix->style, style) == 0) return true;
  return false;
}

}    // namespace

// In the constructor: what `integrate yes` needs of the deck.
void FixPressQuasistatic::check_integration_style()
{
  if (!integrate) return;
  if (igroup != 0)
    error->all(FLERR, "fix press/quasistatic: 'integrate yes' integrates every grain and needs group all, got "
                      "group {}; expected 'fix ID all press/quasistatic ... integrate yes', or 'integrate no' (the "
                      "default) with fix nve/sphere",
               group->names[igroup]);
  if (!atom->rmass_flag)
    error->all(FLERR, "fix press/quasistatic: 'integrate yes' needs per-atom masses, radius, omega and torque "
                      "(atom_style sphere), as fix nve/sphere");
  time_integrate = 1;
}

// In init(): no other integrator, and which passes may be shared (the fix list may change between runs).
void FixPressQuasistatic::plan_integration()
{
  fused_remap = fused_sums = false;
  if (!integrate) return;
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix press/quasistatic: 'integrate yes' does not support run_style respa; expected run_style "
                      "verlet, or 'integrate no' with fix nve/sphere");
  for (const auto &other : modify->get_fix_list())
    if (other != this && other->time_integrate)
      error->all(FLERR, "fix press/quasistatic: 'integrate yes' makes fix {} the grains' integrator, and fix {} "
                        "(style {}) integrates them too; expected either 'integrate yes' and no other time "
                        "integrator, or 'integrate no' (the default) with fix nve/sphere",
                 id, other->id, other->style);
  int pointlike = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->radius[i] == 0.0) pointlike = 1;
  int any_pointlike = 0;
  MPI_Allreduce(&pointlike, &any_pointlike, 1, MPI_INT, MPI_MAX, world);
  if (any_pointlike)
    error->all(FLERR, "fix press/quasistatic: 'integrate yes' needs extended particles (radius > 0), as fix "
                      "nve/sphere");

  // The first half step may carry the remap when no other fix's initial_integrate, and no
  // post_integrate before this fix's, comes between them; the second half kick may carry the sums
  // when no final_integrate after it, and no end_of_step before it that changes the atoms, does.
  fused_remap = fused_sums = true;
  bool after = false;
  for (int k = 0; k < modify->nfix; k++) {
    const Fix *other = modify->fix[k];
    const int mask = modify->fmask[k];
    if (other == this) {
      after = true;
      continue;
    }
    if (mask & INITIAL_INTEGRATE) fused_remap = false;
    if (!after && (mask & POST_INTEGRATE)) fused_remap = false;
    if (after && (mask & FINAL_INTEGRATE)) fused_sums = false;
    if (!after && (mask & END_OF_STEP) && !leaves_atoms_at_end_of_step(other)) fused_sums = false;
  }
}

void FixPressQuasistatic::initial_integrate(int)
{
  if (fused_remap) remap_cell(next_cell_shape(), true);
  else first_half_step(nullptr);
}

void FixPressQuasistatic::final_integrate()
{
  second_half_kick();
}

namespace {

// One pass of FixNVESphere over the atoms, on local copies of each grain's v, omega and x (the
// compiler keeps them in registers, which it cannot prove safe for the atom arrays). FIRST: the
// first half (v += dtfm f, x += dtv v, omega += dtirotate torque), then with MORE the remap; else the
// second half kick, then with MORE the sums.
template <bool FIRST, bool MORE>
void verlet_pass(Atom *atom, isopack::SphereKickFactors &kick, double dtv, const isopack::AffineRemap *remap,
                 isopack::StepGrainSums *sums)
{
  double *__restrict x = atom->x[0], *__restrict v = atom->v[0], *__restrict omega = atom->omega[0];
  const double *__restrict f = atom->f[0], *__restrict torque = atom->torque[0];
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int nlocal = atom->nlocal;
  isopack::StepGrainSums local;    // in registers where the compiler can
  for (int i = 0; i < nlocal; i++) {
    const double *factors = kick.of(i, rmass[i], radius[i]);
    double vi[3], wi[3], xi[3];
    isopack::copy3(&v[3 * i], vi);
    isopack::copy3(&omega[3 * i], wi);
    isopack::half_kick(factors, &f[3 * i], &torque[3 * i], vi, wi);
    isopack::copy3(vi, &v[3 * i]);
    isopack::copy3(wi, &omega[3 * i]);
    if (FIRST) {
      isopack::copy3(&x[3 * i], xi);
      isopack::drift(dtv, vi, xi);
      if (MORE) remap->apply(xi);
      isopack::copy3(xi, &x[3 * i]);
    } else if (MORE) {
      local.add_kinetic(rmass[i], vi);
      local.add_grain(rmass[i], radius[i], vi, wi);
    }
  }
  if (!FIRST && MORE) *sums = local;
}

}    // namespace

// FixNVESphere::initial_integrate, each position then carried into the new cell when remap is given
// (as remap_atoms() does after it).
void FixPressQuasistatic::first_half_step(const isopack::AffineRemap *remap)
{
  kick_factors.start(0.5 * update->dt * force->ftm2v, atom->nlocal);    // FixNVE::init's dtf
  if (remap) {
    const isopack::AffineRemap map = *remap;    // a local copy: its members stay in registers
    verlet_pass<true, true>(atom, kick_factors, update->dt, &map, nullptr);
  } else {
    verlet_pass<true, false>(atom, kick_factors, update->dt, nullptr, nullptr);
  }
}

// FixNVESphere::final_integrate; with fused_sums, also the sums sum_atoms() would make next in
// end_of_step from the kicked values, kept for it (it uses them when every value is finite, and
// else sums them itself, to name the grains).
void FixPressQuasistatic::second_half_kick()
{
  kick_factors.start(0.5 * update->dt * force->ftm2v, atom->nlocal);
  if (!fused_sums) {
    verlet_pass<false, false>(atom, kick_factors, update->dt, nullptr, nullptr);
    return;
  }
  isopack::StepGrainSums sums;
  verlet_pass<false, true>(atom, kick_factors, update->dt, nullptr, &sums);
  kicked_sums = sums;
  kicked_sums_step = update->ntimestep;
}
