/* ----------------------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md).
   The LAMMPS plumbing: settings, coefficients, init, restart, the choice of loop each force
   evaluation takes; the loops are in pair_gran_hertz_mindlin_batched.cpp (the common step),
   _scalar.cpp (set-up, recording, dissipation; the measurement interface) and _near.cpp (the
   near-pair list). The history pattern follows src/GRANULAR/pair_granular.cpp.
------------------------------------------------------------------------- */

#include "pair_gran_hertz_mindlin.h"

#include "cell_controller.h"
#include "contact_batch.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

// Fixed IDs, unique to the plugin: a numbered ID (as gran/hertz/history uses) changes after `clear`
// and the history in a restart file would no longer find its fix (lammps-notes.md).
static const char HISTORY_FIX_ID[] = "ISOPACK_HERTZ_MINDLIN_HISTORY";
static const char HISTORY_DUMMY_ID[] = "ISOPACK_HERTZ_MINDLIN_HISTORY_DUMMY";
static const char COEFF_USAGE[] = "pair_coeff I J E nu mu zeta";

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
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(youngs_pair);
    memory->destroy(poisson_pair);
    memory->destroy(mu_pair);
    memory->destroy(zeta_pair);
    delete[] contact_coeffs[0];
    delete[] contact_coeffs;
    delete[] maxrad;
  }
}

void PairGranHertzMindlin::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(youngs_pair, n, n, "pair:youngs");
  memory->create(poisson_pair, n, n, "pair:poisson");
  memory->create(mu_pair, n, n, "pair:mu");
  memory->create(zeta_pair, n, n, "pair:zeta");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  contact_coeffs = new isopack::ContactCoefficients *[n];
  contact_coeffs[0] = new isopack::ContactCoefficients[n * n]();
  for (int i = 1; i < n; i++) contact_coeffs[i] = contact_coeffs[0] + i * n;
  maxrad = new double[n]();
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

void PairGranHertzMindlin::coeff(int narg, char **arg)
{
  if (narg != 6)
    error->all(FLERR, "Pair_coeff gran/hertz/mindlin takes 6 arguments, got {}; expected: {}", narg,
               COEFF_USAGE);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double youngs = utils::numeric(FLERR, arg[2], false, lmp);
  const double poisson = utils::numeric(FLERR, arg[3], false, lmp);
  const double mu = utils::numeric(FLERR, arg[4], false, lmp);
  const double zeta = utils::numeric(FLERR, arg[5], false, lmp);
  const std::string problem = coefficient_problem(youngs, poisson, mu, zeta);
  if (!problem.empty()) error->all(FLERR, "Pair_coeff gran/hertz/mindlin: {} ({})", problem, COEFF_USAGE);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      youngs_pair[i][j] = youngs;
      poisson_pair[i][j] = poisson;
      mu_pair[i][j] = mu;
      zeta_pair[i][j] = zeta;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients: no type pair matches");
}

// What is wrong with a set of coefficients ("" if nothing): pair_coeff and restart files alike, and
// NaN or infinity is never in range.
std::string PairGranHertzMindlin::coefficient_problem(double youngs, double poisson, double mu, double zeta)
{
  if (!(youngs > 0.0 && std::isfinite(youngs))) return fmt::format("Young's modulus E = {} must be > 0", youngs);
  // -1 < nu <= 1/2: the bulk and shear moduli of an isotropic elastic solid are positive (1/2: incompressible)
  if (!(poisson > -1.0 && poisson <= 0.5))
    return fmt::format("Poisson ratio nu = {} must be a number in (-1, 0.5]", poisson);
  if (!(mu >= 0.0 && std::isfinite(mu))) return fmt::format("friction coefficient mu = {} must be >= 0", mu);
  if (!(zeta >= 0.0 && std::isfinite(zeta))) return fmt::format("damping ratio zeta = {} must be >= 0", zeta);
  return "";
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

  if (!fix_history) {
    auto command = fmt::format("{} all NEIGH_HISTORY {}", HISTORY_FIX_ID, HISTORY_SIZE);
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

// (LAMMPS's Pair::init() has checked that every I I entry is set: "All pair coeffs are not set")
void PairGranHertzMindlin::mix_coefficients(int i, int j)
{
  if (setflag[i][j]) return;
  mu_pair[i][j] = std::sqrt(mu_pair[i][i] * mu_pair[j][j]);
  zeta_pair[i][j] = std::sqrt(zeta_pair[i][i] * zeta_pair[j][j]);
}

double PairGranHertzMindlin::init_one(int i, int j)
{
  mix_coefficients(i, j);
  isopack::ContactCoefficients c;
  if (setflag[i][j] && i != j) {
    // An explicit I J entry describes the pair as one material on both sides.
    c.effective_modulus = isopack::effective_modulus(youngs_pair[i][j], poisson_pair[i][j],
                                                     youngs_pair[i][j], poisson_pair[i][j]);
    c.effective_shear_modulus = isopack::effective_shear_modulus(youngs_pair[i][j], poisson_pair[i][j],
                                                                 youngs_pair[i][j], poisson_pair[i][j]);
  } else {
    c.effective_modulus = isopack::effective_modulus(youngs_pair[i][i], poisson_pair[i][i],
                                                     youngs_pair[j][j], poisson_pair[j][j]);
    c.effective_shear_modulus = isopack::effective_shear_modulus(youngs_pair[i][i], poisson_pair[i][i],
                                                                 youngs_pair[j][j], poisson_pair[j][j]);
  }
  c.friction = mu_pair[i][j];
  c.damping_ratio = zeta_pair[i][j];
  contact_coeffs[i][j] = contact_coeffs[j][i] = c;
  mu_pair[j][i] = mu_pair[i][j];
  zeta_pair[j][i] = zeta_pair[i][j];
  return maxrad[i] + maxrad[j];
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
  if (advance && !recording && !options.track_dissipation) compute_batched(eflag, gradient, affine);
  else compute_scalar(eflag, gradient, affine, advance);
  check_coincident();

  pvector[0] = local_dissipation;
  if (vflag_fdotr) virial_fdotr_compute();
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

void PairGranHertzMindlin::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (!setflag[i][j]) continue;
      const double values[4] = {youngs_pair[i][j], poisson_pair[i][j], mu_pair[i][j], zeta_pair[i][j]};
      fwrite(values, sizeof(double), 4, fp);
    }
  }
}

void PairGranHertzMindlin::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      double values[4];
      if (me == 0) utils::sfread(FLERR, values, sizeof(double), 4, fp, nullptr, error);
      MPI_Bcast(values, 4, MPI_DOUBLE, 0, world);
      const std::string problem = coefficient_problem(values[0], values[1], values[2], values[3]);
      if (!problem.empty())
        error->all(FLERR, "Pair gran/hertz/mindlin: the restart file holds bad coefficients for types {} {}: {}", i, j,
                   problem);
      youngs_pair[i][j] = values[0];
      poisson_pair[i][j] = values[1];
      mu_pair[i][j] = values[2];
      zeta_pair[i][j] = values[3];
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

void *PairGranHertzMindlin::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "dissipated_energy") == 0) return &local_dissipation;
  if (strcmp(name, "near") == 0) return &near_pairs.enabled;    // a bool: pair_style keyword near
  return nullptr;
}

double PairGranHertzMindlin::memory_usage()
{
  return static_cast<double>(records.capacity() * sizeof(isopack::ContactRecord));
}

