// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md), its near-pair list:
   the pairs of LAMMPS's half list that may touch, flattened, and when to make them again.
------------------------------------------------------------------------- */

#include "pair_gran_hertz_mindlin_loops.h"

#include "atom.h"
#include "fix_neigh_history.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;

namespace {
// Largest square of the change of one coordinate: |x - x0|^2 <= 3 times this for every atom. One
// contiguous loop over the coordinates, so that it vectorises.
ISOPACK_BATCH_CLONES
double largest_coordinate_change_sq(const double *__restrict now, const double *__restrict then, int n)
{
  double largest = 0.0;
#pragma omp simd reduction(max : largest)
  for (int k = 0; k < n; k++) {
    const double change = now[k] - then[k];
    largest = change * change > largest ? change * change : largest;
  }
  return largest;
}
}    // namespace

// The pairs of the half neighbour list that may touch before the list is next made, flattened in
// (ii, jj) order. Flat, so that the walk is a single loop, without the inner loop per atom i whose
// exit, at a different count for every atom, the branch predictor misses. Near, so that the walk
// skips most pairs that do not touch (a third of LAMMPS's list in a dense packing): a pair is kept
// if its gap is below a margin (a fraction of the skin) when the list is made, and the list is made
// again when LAMMPS rebuilds its own (neighbor->ago is 0 on the step of a build; every set-up too,
// since neighbor->ncalls restarts at each run) or when some atom, local or ghost, has moved by half
// the margin, so that no pair left out can touch. The margin grows where that happens within a few
// steps, up to the skin (all of LAMMPS's list, no check), and shrinks where the list lives long.
// `pair_style ... near no` makes the margin the skin: the walk then covers LAMMPS's whole list. So
// does a fix adapt: it may change radii between two builds, and the walk then reads them each step.
void PairGranHertzMindlin::update_near_pairs()
{
  NearPairs &near = near_pairs;
  const double skin = neighbor->skin;
  if (!near.enabled || near.radii_may_change) near.margin = skin;
  else if (near.margin == 0.0) near.margin = skin / 8.0;
  else if (update->setupflag) near.margin = MIN(MAX(near.margin, skin / 32.0), skin);    // the skin may have changed
  const int coordinates = 3 * (atom->nlocal + atom->nghost);
  near.evaluations++;
  const bool list_rebuilt = neighbor->ago == 0 || update->setupflag || near.source != list;
  if (!list_rebuilt && near.margin >= skin) return;
  if (!list_rebuilt && static_cast<int>(near.positions.size()) == coordinates &&
      12.0 * largest_coordinate_change_sq(atom->x[0], near.positions.data(), coordinates) <=
          near.margin * near.margin)
    return;
  if (!list_rebuilt && near.evaluations < 25) near.margin = MIN(2.0 * near.margin, skin);
  else if (near.evaluations > 1000) near.margin = MAX(0.5 * near.margin, skin / 32.0);
  make_near_pairs(list_rebuilt);
}

// list_rebuilt: LAMMPS has made its list (or may have) since these pairs were made; fix
// NEIGH_HISTORY's pre_exchange() has then had their history (hand_back_history()), and their slots
// are gone.
void PairGranHertzMindlin::make_near_pairs(bool list_rebuilt)
{
  NearPairs &near = near_pairs;
  if (!list_rebuilt) hand_back_history();
  near.holding = false;
  near.source = list;
  near.evaluations = 0;
  near.pairs.clear();
  near.touch.clear();
  near.history.clear();
  near.slots.clear();
  const bool whole_list = near.margin >= neighbor->skin;
  const double *xf = atom->x[0];
  const double *radius = atom->radius;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xf[3 * i + 0] - xf[3 * j + 0];
      const double dely = xf[3 * i + 1] - xf[3 * j + 1];
      const double delz = xf[3 * i + 2] - xf[3 * j + 2];
      const double reach = radius[i] + radius[j] + near.margin;
      if (whole_list || delx * delx + dely * dely + delz * delz < reach * reach) {
        int *touch = &fix_history->firstflag[i][jj];
        double *history = &fix_history->firstvalue[i][HISTORY_SIZE * jj];
        near.pairs.push_back({i, j});
        near.touch.push_back(*touch);
        near.history.insert(near.history.end(), history, history + HISTORY_SIZE);
        near.slots.push_back({touch, history});
      } else if (fix_history->firstflag[i][jj]) {
        // apart by more than the margin: as the walk would, it comes apart
        fix_history->firstflag[i][jj] = 0;
        for (int m = 0; m < HISTORY_SIZE; m++) fix_history->firstvalue[i][HISTORY_SIZE * jj + m] = 0.0;
      }
    }
  }
  near.holding = true;
  if (whole_list) near.positions.clear();
  else near.positions.assign(xf, xf + 3 * (atom->nlocal + atom->nghost));
  note_uniform_grains();
}

void PairGranHertzMindlin::hand_back_history()
{
  NearPairs &near = near_pairs;
  if (!near.holding) return;
  const int npairs = static_cast<int>(near.pairs.size());
  for (int p = 0; p < npairs; p++) {
    *near.slots[p].touch = near.touch[p];
    for (int m = 0; m < HISTORY_SIZE; m++) near.slots[p].history[m] = near.history[HISTORY_SIZE * p + m];
  }
  near.holding = false;
  near.source = nullptr;    // made again at the next evaluation: LAMMPS may rebuild its list now
}

// Whether every local and ghost atom has the radius and mass of the first (exactly: the batched
// loop then takes them as constants, the same bits).
void PairGranHertzMindlin::note_uniform_grains()
{
  NearPairs &near = near_pairs;
  const int nall = atom->nlocal + atom->nghost;
  near.uniform_grains = !near.radii_may_change && nall > 0;
  if (!near.uniform_grains) return;
  near.radius = atom->radius[0];
  near.mass = atom->rmass[0];
  for (int i = 1; i < nall && near.uniform_grains; i++)
    near.uniform_grains = atom->radius[i] == near.radius && atom->rmass[i] == near.mass;
}
