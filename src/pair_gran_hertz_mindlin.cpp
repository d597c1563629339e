// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md).
   The LAMMPS plumbing: the history fix, the pair_style settings and their restart form, init, the
   choice of loop each force evaluation takes; the per-type coefficients (pair_coeff, mixing, their
   restart form) are in pair_gran_hertz_mindlin_coefficients.cpp, the loops in
   pair_gran_hertz_mindlin_batched.cpp (the common step), _scalar.cpp (set-up, recording,
   dissipation; the measurement interface) and _near.cpp (the near-pair list). The history pattern
   follows src/GRANULAR/pair_granular.cpp.
------------------------------------------------------------------------- */

#include "pair_gran_hertz_mindlin.h"

#include "cell_controller.h"
#include "contact_batch.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "fix_dummy.h"
#include "fix_neigh_history_gran_hertz_mindlin.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

// Fixed IDs, unique to the plugin: a numbered ID (as gran/hertz/history uses) changes after `clear`
// and the history in a restart file would no longer find its fix (doc/lammps-facts.md, "Contact history").
static const char HISTORY_FIX_ID[] = "ISOPACK_HERTZ_MINDLIN_HISTORY";
static const char HISTORY_DUMMY_ID[] = "ISOPACK_HERTZ_MINDLIN_HISTORY_DUMMY";

PairGranHertzMindlin::PairGranHertzMindlin(LAMMPS *lmp) :
    Pair(lmp), affine_flag(1), youngs_pair(nullptr), poisson_pair(nullptr), mu_pair(nullptr),
    zeta_pair(nullptr), contact_coeffs(nullptr), dt(0.0), maxrad(nullptr), fix_history(nullptr),
    local_dissipation(0.0), recording(false), records_timestep(-1), sum_stiffness(false),
    stiffness_sums_timestep(-1)
{
  single_enable = 0;
  restartinfo = 1;
  finitecutflag = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  // T changes sign when i and j swap, the previous stiffness does not.
  nondefault_history_transfer = 1;
  nextra = 1;    // pvector[0]: dissipated energy, for compute pair
  pvector = new double[nextra]();
  // One instance only: its contact history lives in the fix of a fixed ID (pair_style hybrid with
  // it twice would make the second replace the first's placeholder, then fail in init_style()).
  if (modify->get_fix_by_id(HISTORY_DUMMY_ID) || modify->get_fix_by_id(HISTORY_FIX_ID))
    error->all(FLERR, "Pair style gran/hertz/mindlin can be used only once (e.g. once in pair_style hybrid): its "
                      "contact history is kept by one fix; give per-type coefficients with pair_coeff I J instead");
  // Placeholder, replaced by the history fix in init_style(), so that the history fix keeps the
  // position of the pair_style command in the fix list.
  modify->add_fix(std::string(HISTORY_DUMMY_ID) + " all DUMMY");
}

PairGranHertzMindlin::~PairGranHertzMindlin()
{
  if (copymode) return;
  delete[] pvector;
  if (modify->get_fix_by_id(HISTORY_FIX_ID)) modify->delete_fix(HISTORY_FIX_ID);
  if (modify->get_fix_by_id(HISTORY_DUMMY_ID)) modify->delete_fix(HISTORY_DUMMY_ID);
  if (allocated) deallocate();
}

/* ---------------------------------------------------------------------- */

void PairGranHertzMindlin::settings(int narg, char **arg)
{
  const char *expected = "expected: pair_style gran/hertz/mindlin [coulomb elastic|total] "
                         "[rescale yes|no] [affine yes|no] [dissipation yes|no] [near yes|no]";
  // LAMMPS calls settings() again on this instance when the same pair_style is given again: a
  // keyword left out takes its default, not the value of the previous command
  options = isopack::LawOptions();
  affine_flag = 1;
  near_pairs.enabled = true;
  for (int iarg = 0; iarg < narg; iarg += 2) {
    const std::string keyword = arg[iarg];
    if (keyword != "coulomb" && keyword != "rescale" && keyword != "affine" && keyword != "dissipation" &&
        keyword != "near")
      error->all(FLERR, "Unknown pair_style gran/hertz/mindlin keyword '{}'; {}", keyword, expected);
    if (iarg + 1 >= narg)
      error->all(FLERR, "Pair_style gran/hertz/mindlin keyword '{}' needs a value; {}", keyword, expected);
    const std::string value = arg[iarg + 1];
    if (keyword == "coulomb") {
      if (value != "elastic" && value != "total")
        error->all(FLERR, "Pair_style gran/hertz/mindlin coulomb '{}': expected elastic or total", value);
      options.coulomb_total = value == "total";
    } else {
      const bool flag = utils::logical(FLERR, value, false, lmp) != 0;
      if (keyword == "rescale") options.rescale = flag;
      else if (keyword == "dissipation") options.track_dissipation = flag;
      else if (keyword == "near") near_pairs.enabled = flag;
      else affine_flag = flag ? 1 : 0;
    }
  }
}

// The settings as ints: a negative count, then that many flags. Files written before `near` was
// stored begin with the first of four flags (0 or 1), and read as near yes.
static constexpr int RESTART_FLAGS = 5;

void PairGranHertzMindlin::write_restart_settings(FILE *fp)
{
  const int flags[1 + RESTART_FLAGS] = {-RESTART_FLAGS, options.coulomb_total ? 1 : 0, options.rescale ? 1 : 0,
                                        affine_flag, options.track_dissipation ? 1 : 0, near_pairs.enabled ? 1 : 0};
  fwrite(flags, sizeof(int), 1 + RESTART_FLAGS, fp);
}

void PairGranHertzMindlin::read_restart_settings(FILE *fp)
{
  int flags[1 + RESTART_FLAGS] = {0, 0, 0, 0, 0, 1};
  if (comm->me == 0) {
    utils::sfread(FLERR, flags, sizeof(int), 1, fp, nullptr, error);
    const int count = flags[0] < 0 ? -flags[0] : 4;
    if (count > RESTART_FLAGS)
      error->one(FLERR, "Pair gran/hertz/mindlin: the restart file holds {} settings, this plugin knows {}: it was "
                        "written by a newer IsoPack", count, RESTART_FLAGS);
    if (flags[0] >= 0) {    // the old form: flags[0] was the first flag
      flags[1] = flags[0];
      utils::sfread(FLERR, &flags[2], sizeof(int), count - 1, fp, nullptr, error);
    } else {
      utils::sfread(FLERR, &flags[1], sizeof(int), count, fp, nullptr, error);
    }
  }
  MPI_Bcast(flags, 1 + RESTART_FLAGS, MPI_INT, 0, world);
  options.coulomb_total = flags[1] != 0;
  options.rescale = flags[2] != 0;
  affine_flag = flags[3];
  options.track_dissipation = flags[4] != 0;
  near_pairs.enabled = flags[5] != 0;
}

/* ---------------------------------------------------------------------- */

void PairGranHertzMindlin::init_style()
{
  if (domain->dimension != 3) error->all(FLERR, "Pair style gran/hertz/mindlin requires a 3d simulation");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Pair style gran/hertz/mindlin requires atom style sphere "
                      "(per-atom radius, rmass, omega, torque)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair style gran/hertz/mindlin requires ghost velocities: use comm_modify vel yes");

  neighbor->add_request(this, NeighConst::REQ_SIZE | NeighConst::REQ_HISTORY);
  dt = update->dt;
  // A fix adapt may change radii (and masses) between two builds of the list: the near pairs and the
  // batched loop's uniform grains assume they change only with the atoms (_near.cpp).
  near_pairs.radii_may_change = false;
  for (const Fix *fix : modify->get_fix_list())
    if (utils::strmatch(fix->style, "^adapt")) near_pairs.radii_may_change = true;

  if (!fix_history) {
    auto command = fmt::format("{} all {} {}", HISTORY_FIX_ID, FixNeighHistoryGranHertzMindlin::STYLE, HISTORY_SIZE);
    fix_history = dynamic_cast<FixNeighHistory *>(modify->replace_fix(HISTORY_DUMMY_ID, command, 1));
    fix_history->pair = this;
  }

  // Cutoff of a type pair: sum of the largest radii present, known again after read_restart.
  const int ntypes = atom->ntypes;
  std::vector<double> local_max(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    local_max[atom->type[i]] = MAX(local_max[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(&local_max[1], &maxrad[1], ntypes, MPI_DOUBLE, MPI_MAX, world);
}

void PairGranHertzMindlin::reset_dt()
{
  dt = update->dt;
}

// Velocity gradient of the cell, L = (dh/dt) h^-1 (upper triangular, Voigt order of domain->h),
// so that the affine relative velocity of two grains is L r (doc/model.md section 2).
void PairGranHertzMindlin::affine_gradient(double *gradient) const
{
  for (int k = 0; k < 6; k++) gradient[k] = 0.0;
  if (!affine_flag || domain->deform_vremap) return;
  const double *rate = domain->h_rate;
  const double *inverse = domain->h_inv;
  gradient[0] = rate[0] * inverse[0];
  gradient[1] = rate[1] * inverse[1];
  gradient[2] = rate[2] * inverse[2];
  gradient[3] = rate[1] * inverse[3] + rate[3] * inverse[2];
  gradient[4] = rate[0] * inverse[4] + rate[5] * inverse[3] + rate[4] * inverse[2];
  gradient[5] = rate[0] * inverse[5] + rate[5] * inverse[1];
}

/* ---------------------------------------------------------------------- */

void PairGranHertzMindlin::request_stiffness_sums()
{
  if (!stiffness_sums) stiffness_sums = std::make_unique<isopack::AffineStiffnessSums>();
  sum_stiffness = true;
}

void PairGranHertzMindlin::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  const bool advance = update->setupflag == 0;

  double gradient[6];
  affine_gradient(gradient);
  const bool affine = gradient[0] != 0.0 || gradient[1] != 0.0 || gradient[2] != 0.0 ||
      gradient[3] != 0.0 || gradient[4] != 0.0 || gradient[5] != 0.0;

  recording = contact_records_wanted();
  if (recording) {
    records.clear();
    records_timestep = update->ntimestep;
  }
  if (sum_stiffness) {
    *stiffness_sums = isopack::AffineStiffnessSums();
    stiffness_sums_timestep = update->ntimestep;
  }

  // The batch kernel knows neither contact records nor the dissipation tally, and it always
  // advances the history: the set-up evaluation and those runs keep the scalar law.
  coincident[0] = coincident[1] = 0;
  sum_contact_virial = vflag_fdotr != 0;
  contact_virial.clear();
  if (advance && !recording && !options.track_dissipation) compute_batched(eflag, gradient, affine);
  else compute_scalar(eflag, gradient, affine, advance);
  check_coincident();

  pvector[0] = local_dissipation;
  if (vflag_fdotr) contact_virial.add_to(virial);
}

void PairGranHertzMindlin::note_coincident(int i, int j)
{
  if (coincident[0]) return;
  coincident[0] = atom->tag[i];
  coincident[1] = atom->tag[j];
}

// Two grains at the same position. At set-up (where a data file, create_atoms or a restart brings
// them) every rank decides together; during a run (only after a blow-up) the rank that sees them
// stops alone, without a collective call at every step.
void PairGranHertzMindlin::check_coincident()
{
  const char *message = "Pair gran/hertz/mindlin: grains {} and {} are at the same position at step {} (distance 0: "
                        "no contact normal); remove one of them (a duplicated grain in the data file or create_atoms?)";
  if (update->setupflag) {
    std::vector<tagint> all(2 * comm->nprocs);
    MPI_Allgather(coincident, 2, MPI_LMP_TAGINT, all.data(), 2, MPI_LMP_TAGINT, world);
    for (int r = 0; r < comm->nprocs; r++)
      if (all[2 * r]) error->all(FLERR, message, all[2 * r], all[2 * r + 1], update->ntimestep);
  } else if (coincident[0]) {
    error->one(FLERR, message, coincident[0], coincident[1], update->ntimestep);
  }
}

void PairGranHertzMindlin::transfer_history(double *source, double *target, int, int)
{
  target[0] = -source[0];
  target[1] = -source[1];
  target[2] = -source[2];
  target[3] = source[3];
}

/* ---------------------------------------------------------------------- */

void *PairGranHertzMindlin::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "dissipated_energy") == 0) return &local_dissipation;
  if (strcmp(name, "near") == 0) return &near_pairs.enabled;    // a bool: pair_style keyword near
  // a bool: this rank's atoms were all of one radius and one mass when the near pairs were last made
  if (strcmp(name, "uniform_grains") == 0) return &near_pairs.uniform_grains;
  return nullptr;
}

double PairGranHertzMindlin::memory_usage()
{
  const NearPairs &near = near_pairs;
  const size_t near_bytes = near.pairs.capacity() * sizeof(NearPairs::Pair) + near.touch.capacity() * sizeof(int) +
      near.history.capacity() * sizeof(double) + near.slots.capacity() * sizeof(NearPairs::Slot) +
      near.positions.capacity() * sizeof(double);
  return static_cast<double>(records.capacity() * sizeof(isopack::ContactRecord) + near_bytes);
}

