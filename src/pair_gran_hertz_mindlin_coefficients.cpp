// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md), its per-type
   coefficients: the arrays, pair_coeff and its checks, the mixing of init_one(), and the
   coefficients in restart files (the pair_style settings and theirs are in
   pair_gran_hertz_mindlin.cpp).
------------------------------------------------------------------------- */

#include "pair_gran_hertz_mindlin.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"

#include <cmath>

using namespace LAMMPS_NS;

static const char COEFF_USAGE[] = "pair_coeff I J E nu mu zeta";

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

void PairGranHertzMindlin::deallocate()
{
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

/* ---------------------------------------------------------------------- */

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
  if (!allocated) allocate();    // allocating twice would leak; LAMMPS reads a restart into a new style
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
