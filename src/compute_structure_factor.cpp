// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: compute structure/factor (doc/compute_structure_factor.md).
   Every rank spreads its own atoms on a full M^3 grid; the grids and the self-term sums are added
   on rank 0 (MPI_Reduce), which does the FFT and binning and broadcasts the table. This costs
   M^3 doubles per rank, fine for M <= 128.
------------------------------------------------------------------------- */

#include "compute_structure_factor.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include "structure_factor.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

static const char USAGE[] = "compute ID group structure/factor grid M kmax K [bins B]";
static constexpr int LARGEST_GRID = 128;

ComputeStructureFactor::ComputeStructureFactor(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), grid_size(0), kmax(0.0), nbins(0), table(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 1 >= narg)
      error->all(FLERR, "compute structure/factor: keyword {} needs a value; usage: {}", arg[iarg], USAGE);
    if (strcmp(arg[iarg], "grid") == 0) {
      grid_size = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (grid_size < 2 || grid_size > LARGEST_GRID)
        error->all(FLERR, "compute structure/factor: grid M must be an integer from 2 to {}, got {}", LARGEST_GRID,
                   arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "kmax") == 0) {
      kmax = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (kmax <= 0.0)
        error->all(FLERR, "compute structure/factor: kmax must be a wavenumber > 0 (1/distance), got {}",
                   arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "bins") == 0) {
      nbins = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nbins < 1) error->all(FLERR, "compute structure/factor: bins B must be an integer >= 1, got {}", arg[iarg + 1]);
    } else {
      error->all(FLERR, "compute structure/factor: unknown keyword {}; usage: {}", arg[iarg], USAGE);
    }
    iarg += 2;
  }
  if (grid_size == 0 || kmax == 0.0)
    error->all(FLERR, "compute structure/factor needs both grid M and kmax K; usage: {}", USAGE);
  if (domain->dimension != 3) error->all(FLERR, "compute structure/factor requires a 3d system");
  if (domain->triclinic) error->all(FLERR, "compute structure/factor requires an orthogonal box");
  if (!domain->xperiodic || !domain->yperiodic || !domain->zperiodic)
    error->all(FLERR, "compute structure/factor requires a box periodic in x, y and z");
  require_resolved_kmax();
  // default: bins as wide as the fundamental 2 pi / L of the longest side, at the box of now
  if (nbins == 0) {
    const double longest = std::max(domain->xprd, std::max(domain->yprd, domain->zprd));
    nbins = std::max(1, static_cast<int>(std::lround(kmax * longest / (2.0 * M_PI))));
  }

  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = 3;
  extarray = 0;
  memory->create(table, nbins, 3, "structure/factor:table");
  for (int b = 0; b < nbins; ++b) table[b][0] = table[b][1] = table[b][2] = 0.0;
  array = table;
}

ComputeStructureFactor::~ComputeStructureFactor()
{
  memory->destroy(table);
}

void ComputeStructureFactor::require_resolved_kmax() const
{
  const double nyquist = isopack::nyquist_wavenumber(grid_size, {domain->xprd, domain->yprd, domain->zprd});
  if (kmax > nyquist)
    error->all(FLERR,
               "compute structure/factor: kmax {} exceeds the Nyquist wavenumber pi M / L = {} of grid {} in the "
               "current box; lower kmax or raise grid M",
               kmax, nyquist, grid_size);
}

void ComputeStructureFactor::compute_array()
{
  invoked_array = update->ntimestep;
  require_resolved_kmax();
  const std::array<double, 3> length = {domain->xprd, domain->yprd, domain->zprd};
  isopack::CicGrid grid(grid_size);
  double **x = atom->x;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i)
    if (mask[i] & groupbit)
      grid.add_point({(x[i][0] - domain->boxlo[0]) / length[0], (x[i][1] - domain->boxlo[1]) / length[1],
                      (x[i][2] - domain->boxlo[2]) / length[2]});

  const int cells = static_cast<int>(grid.density.size());
  const bool root = comm->me == 0;
  MPI_Reduce(root ? MPI_IN_PLACE : grid.density.data(), grid.density.data(), cells, MPI_DOUBLE, MPI_SUM, 0, world);
  MPI_Reduce(root ? MPI_IN_PLACE : grid.self_coefficients.data(), grid.self_coefficients.data(), 8, MPI_DOUBLE,
             MPI_SUM, 0, world);
  MPI_Reduce(root ? MPI_IN_PLACE : &grid.points, &grid.points, 1, MPI_DOUBLE, MPI_SUM, 0, world);

  std::vector<double> flat(3 * static_cast<size_t>(nbins), 0.0);
  if (root && grid.points > 0.0) {
    const auto rows = isopack::gridded_structure_factor(grid, length, kmax, nbins);
    for (int b = 0; b < nbins; ++b)
      for (int c = 0; c < 3; ++c) flat[3 * b + c] = rows[b][c];
  }
  MPI_Bcast(flat.data(), 3 * nbins, MPI_DOUBLE, 0, world);
  for (int b = 0; b < nbins; ++b)
    for (int c = 0; c < 3; ++c) table[b][c] = flat[3 * b + c];
}

double ComputeStructureFactor::memory_usage()
{
  return static_cast<double>(grid_size) * grid_size * grid_size * sizeof(double) + nbins * 3.0 * sizeof(double);
}
