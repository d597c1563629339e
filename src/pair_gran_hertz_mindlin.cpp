/* ----------------------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md).
   Neighbour loop, contact history storage, tallies and LAMMPS plumbing around the pure contact law
   of contact_law.h. The history pattern follows src/GRANULAR/pair_granular.cpp.
------------------------------------------------------------------------- */

#include "pair_gran_hertz_mindlin.h"

#include "contact_batch.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using isopack::ContactState;
using isopack::TangentialHistory;
using isopack::Vec;

// Fixed IDs, unique to the plugin: a numbered ID (as gran/hertz/history uses) changes after `clear`
// and the history in a restart file would no longer find its fix (lammps-notes.md).
static const char HISTORY_FIX_ID[] = "ISOPACK_HERTZ_MINDLIN_HISTORY";
static const char HISTORY_DUMMY_ID[] = "ISOPACK_HERTZ_MINDLIN_HISTORY_DUMMY";
static const char COEFF_USAGE[] = "pair_coeff I J E nu mu zeta";

// ---------------------------------------------------------------- batched contact evaluation
// The common time step (advance, no records, no dissipation tally) evaluates the touching pairs in
// batches: a scalar pass gathers them into structure-of-arrays form, a branch-free loop (selects
// instead of ifs) evaluates the law of contact_law.h with the same operations, vectorised by the
// compiler, and a scalar pass scatters forces, torques and history in the original order, so that
// every sum is accumulated in the same order as by the scalar loop.
namespace {

using isopack::BATCH;
using isopack::BatchParameters;
using isopack::ContactBatch;

// Dispatched at load time on the CPU (ifunc): SSE2 (any x86-64), AVX2 (x86-64-v3), AVX-512 (x86-64-v4).
// -DISOPACK_NO_BATCH_CLONES builds only the one of the compiler flags.
#if !defined(ISOPACK_NO_BATCH_CLONES) && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__)
#define ISOPACK_BATCH_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define ISOPACK_BATCH_CLONES
#endif

ISOPACK_BATCH_CLONES
void evaluate_batch(ContactBatch *__restrict b, int n, const BatchParameters &p)
{
  isopack::evaluate_batch_kernel(b, n, p);
}

}    // namespace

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
    stiffness_sums = isopack::AffineStiffnessSums();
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
// `pair_style ... near no` makes the margin the skin: the walk then covers LAMMPS's whole list.
void PairGranHertzMindlin::update_near_pairs()
{
  NearPairs &near = near_pairs;
  const double skin = neighbor->skin;
  if (!near.enabled) near.margin = skin;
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
  make_near_pairs();
}

void PairGranHertzMindlin::make_near_pairs()
{
  NearPairs &near = near_pairs;
  near.source = list;
  near.evaluations = 0;
  near.pairs.clear();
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
        near.pairs.push_back({i, j, &fix_history->firstflag[i][jj], &fix_history->firstvalue[i][HISTORY_SIZE * jj]});
      } else if (fix_history->firstflag[i][jj]) {
        // apart by more than the margin: as the walk would, it comes apart
        fix_history->firstflag[i][jj] = 0;
        for (int m = 0; m < HISTORY_SIZE; m++) fix_history->firstvalue[i][HISTORY_SIZE * jj + m] = 0.0;
      }
    }
  }
  if (whole_list) near.positions.clear();
  else near.positions.assign(xf, xf + 3 * (atom->nlocal + atom->nghost));
}

// Both loops walk the pairs alike: a pair that has come apart loses its history (as in pair
// granular), so that a later contact starts unloaded.
template <class Touching>
inline void PairGranHertzMindlin::for_each_touching_pair(Touching &&touching)
{
  update_near_pairs();
  // LAMMPS's per-atom 2d arrays are contiguous: a flat pointer spares the row loads.
  const double *__restrict xf = atom->x[0];
  const double *__restrict radius = atom->radius;
  const NearPairs::Pair *__restrict pairs = near_pairs.pairs.data();
  const int npairs = static_cast<int>(near_pairs.pairs.size());
  for (int p = 0; p < npairs; p++) {
    const int i = pairs[p].i, j = pairs[p].j;
    const double delx = xf[3 * i + 0] - xf[3 * j + 0];
    const double dely = xf[3 * i + 1] - xf[3 * j + 1];
    const double delz = xf[3 * i + 2] - xf[3 * j + 2];
    const double rsq = delx * delx + dely * dely + delz * delz;
    const double radsum = radius[i] + radius[j];
    int &touch = *pairs[p].touch;
    double *history_values = pairs[p].history;
    if (rsq >= radsum * radsum) {
      if (touch) {
        touch = 0;
        for (int m = 0; m < HISTORY_SIZE; m++) history_values[m] = 0.0;
      }
      continue;
    }
    if (rsq == 0.0) {    // no normal: the law would divide by zero (compute() stops the run)
      note_coincident(i, j);
      continue;
    }
    touch = 1;
    touching(i, j, delx, dely, delz, rsq, history_values);
  }
}

namespace {
// Forces obey Newton's third law, torques do not (two lever arms). With newton off, a ghost j gets
// nothing here: its owner evaluates the pair again.
inline void add_pair_loads(double *__restrict f, double *__restrict torque, int i, int j, bool to_j,
                           const double *force, const double *torque_i, const double *torque_j)
{
  for (int d = 0; d < 3; d++) {
    f[3 * i + d] += force[d];
    torque[3 * i + d] += torque_i[d];
  }
  if (!to_j) return;
  for (int d = 0; d < 3; d++) {
    f[3 * j + d] -= force[d];
    torque[3 * j + d] += torque_j[d];
  }
}

// Forces, torques and history of a batch to the atoms and the contacts, in gather order. A free
// function with restrict pointers and no calls: the compiler need not reload the batch after every
// store to f.
void scatter_batch(const ContactBatch *__restrict b, int count, double *__restrict f, double *__restrict torque,
                   int nlocal, int newton_pair)
{
  for (int k = 0; k < count; k++) {
    const int i = b->atoms[k][0], j = b->atoms[k][1];
    b->store_history(k, b->history_location[k]);
    const double force_on_i[3] = {b->fx[k], b->fy[k], b->fz[k]};
    const double torque_on_i[3] = {b->tix[k], b->tiy[k], b->tiz[k]};
    const double torque_on_j[3] = {b->tjx[k], b->tjy[k], b->tjz[k]};
    add_pair_loads(f, torque, i, j, newton_pair || j < nlocal, force_on_i, torque_on_i, torque_on_j);
  }
}
}    // namespace

void PairGranHertzMindlin::compute_batched(int eflag, const double *gradient, bool affine)
{
  if (!batch) batch = std::make_unique<ContactBatch>();
  batch_parameters.dt = dt;
  for (int k = 0; k < 6; k++) batch_parameters.gradient[k] = gradient[k];
  batch_parameters.affine = affine;
  batch_parameters.rescale = options.rescale;
  batch_parameters.coulomb_total = options.coulomb_total;
  batch_parameters.uniform_coefficients = uniform_coefficients();
  batch_parameters.contact_outputs = sum_stiffness || eflag;
  const isopack::ContactCoefficients &c = contact_coeffs[1][1];
  batch_parameters.modulus = c.effective_modulus;
  batch_parameters.shear_modulus = c.effective_shear_modulus;
  batch_parameters.friction = c.friction;
  batch_parameters.damping = c.damping_ratio;

  const int count = gather_touching_pairs(eflag);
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
// returns the fill left for the last evaluation.
int PairGranHertzMindlin::gather_touching_pairs(int eflag)
{
  ContactBatch &b = *batch;
  const double *__restrict vf = atom->v[0];
  const double *__restrict wf = atom->omega[0];
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *type = atom->type;
  const bool uniform = batch_parameters.uniform_coefficients;
  int count = 0;
  for_each_touching_pair([&](int i, int j, double delx, double dely, double delz, double, double *history) {
    const int k = count++;
    b.set_atoms(k, i, j);
    b.history_location[k] = history;
    b.set_contact(k, delx, dely, delz, &vf[3 * i], &vf[3 * j], &wf[3 * i], &wf[3 * j], radius[i], radius[j], rmass[i],
                  rmass[j]);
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
  evaluate_batch(&b, count, batch_parameters);
  scatter_batch(&b, count, atom->f[0], atom->torque[0], atom->nlocal, force->newton_pair);
  // after the scatter, in the same order: the sums are the scalar loop's
  if (sum_stiffness || evflag)
    for (int k = 0; k < count; k++) tally_batch_entry(k, eflag);
}

void PairGranHertzMindlin::tally_batch_entry(int k, int eflag)
{
  const ContactBatch &b = *batch;
  const int i = b.atoms[k][0], j = b.atoms[k][1];
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const tagint *tag = atom->tag;
  if (sum_stiffness && (newton_pair || j < nlocal || tag[i] < tag[j])) {
    const double normal[3] = {b.nx[k], b.ny[k], b.nz[k]};
    stiffness_sums.add_contact_radius(b.contact_radius[k], b.overlap[k], b.distance[k], normal);
  }
  if (!evflag) return;
  double energy = 0.0;
  if (eflag) {
    isopack::ContactForce contact;
    contact.normal_force = b.normal_force[k];
    contact.tangential_force = {b.history[k][0], b.history[k][1], b.history[k][2]};
    contact.tangential_stiffness = b.history[k][3];
    energy = isopack::contact_energy(contact, b.overlap[k]);
  }
  ev_tally_xyz(i, j, nlocal, newton_pair, energy, 0.0, b.fx[k], b.fy[k], b.fz[k], b.separation[k][0],
               b.separation[k][1], b.separation[k][2]);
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

  for_each_touching_pair([&](int i, int j, double delx, double dely, double delz, double rsq, double *history_values) {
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

    const bool counted = newton_pair || j < nlocal || tag[i] < tag[j];
    if (sum_stiffness && counted) {
      const double normal[3] = {state.normal.x, state.normal.y, state.normal.z};
      stiffness_sums.add_contact_radius(contact.contact_radius, state.overlap, distance, normal);
    }
    if (options.track_dissipation && advance && counted)
      local_dissipation += contact.dissipation_rate * dt + contact.stiffness_loss;

    const double energy = eflag || recording ? isopack::contact_energy(contact, state.overlap) : 0.0;
    if (evflag) ev_tally_xyz(i, j, nlocal, newton_pair, energy, 0.0, total.x, total.y, total.z, delx, dely, delz);
    if (recording) record_contact(i, j, tag, counted, state, contact, energy);
  });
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
