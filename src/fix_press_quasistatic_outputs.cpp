// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md): what it gives out, its outputs
   (f_ID, f_ID[i]: press_quasistatic_outputs.h) and the cell's state in restart files, and the origin
   of its strains (fix_modify ID origin here).
------------------------------------------------------------------------- */

#include "fix_press_quasistatic.h"

#include "press_quasistatic_outputs.h"

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

double FixPressQuasistatic::compute_scalar()
{
  return report.equilibrium() ? 1.0 : 0.0;
}

// n is 0-based; the names (press_quasistatic_outputs.h) are the 1-based indices of f_ID[i].
double FixPressQuasistatic::compute_vector(int n)
{
  using namespace isopack::press_output;
  const double pressure_now = mean_target();
  switch (n + 1) {
    case SIGMA1:
    case SIGMA2:
    case SIGMA3:
      return stress[n + 1 - SIGMA1];
    case RATE1:
    case RATE2:
    case RATE3:
      return strain_rate[n + 1 - RATE1];
    case INERTIA: {
      const double fastest = std::max({std::fabs(strain_rate[0]), std::fabs(strain_rate[1]), std::fabs(strain_rate[2]),
                                       std::fabs(shear_rate[0]), std::fabs(shear_rate[1]), std::fabs(shear_rate[2])});
      return isopack::inertia_number(fastest, pressure_now / force->nktv2p, mean_diameter, mean_mass / force->ftm2v);
    }
    case FORCE:
      return report.force_ratio;
    case MOMENT:
      return report.moment_ratio;
    case STRESS_ERROR:
      return report.stress_error;
    case ENERGY:
      return report.energy_ratio;
    case PHI:
      return solid_fraction;
    case SPIN_RELEASES:
      return static_cast<double>(spin_releases);
    case COORDINATION:
      return coordination;
    case ROTATIONAL_ENERGY:
      return rotational_energy_ratio;
    case NETWORK_LOSSES:
      return static_cast<double>(network_losses);
    case STIFFNESS1:
    case STIFFNESS2:
    case STIFFNESS3:
      return stiffness[n + 1 - STIFFNESS1];
    case SIGMA_YZ:
    case SIGMA_XZ:
    case SIGMA_XY:
      return shear_stress[n + 1 - SIGMA_YZ];
    case STRAIN1:
    case STRAIN2:
    case STRAIN3:
      return -std::log(domain->prd[n + 1 - STRAIN1] / reference_length[n + 1 - STRAIN1]);
    case VOLUMETRIC_STRAIN:
      return -std::log(domain->xprd * domain->yprd * domain->zprd /
                       (reference_length[0] * reference_length[1] * reference_length[2]));
    case GAMMA_YZ:
    case GAMMA_XZ:
    case GAMMA_XY:
      return shear_strain[n + 1 - GAMMA_YZ];
    case RATE_YZ:
    case RATE_XZ:
    case RATE_XY:
      return shear_rate[n + 1 - RATE_YZ];
    case PREF:
      return pressure_now;
    case FLIPS:
      return static_cast<double>(flips);
    default:
      return 0.0;
  }
}

/* ----------------------------------------------------------------------
   restart: the cell's state. The stress and stiffness are measured again at set-up from the
   restored configuration, which gives the same values as at the end of the step written.
------------------------------------------------------------------------- */

void FixPressQuasistatic::write_restart(FILE *fp)
{
  // the first 16 entries and the layout marker at 16 are those of the isotropic layout (17 entries)
  const double state[RESTART_SIZE] = {strain_rate[0], strain_rate[1], strain_rate[2],
                                      box_rate[0], box_rate[1], box_rate[2],
                                      static_cast<double>(spin_releases), network.carrying ? 1.0 : 0.0,
                                      static_cast<double>(network_losses),
                                      control_stress[0], control_stress[1], control_stress[2],
                                      control_stiffness[0], control_stiffness[1], control_stiffness[2],
                                      static_cast<double>(control_step), static_cast<double>(RESTART_SIZE),
                                      reference_length[0], reference_length[1], reference_length[2],
                                      shear_strain[0], shear_strain[1], shear_strain[2],
                                      shear_rate[0], shear_rate[1], shear_rate[2], static_cast<double>(flips),
                                      error_integral[0], error_integral[1], error_integral[2]};
  if (comm->me == 0) {
    const int size = sizeof(state);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(state, sizeof(double), RESTART_SIZE, fp);
  }
}

// Restart files of the isotropic layout (before mixed control) hold the first 16 entries only: the
// strains then start from the cell as it is, as with origin here. Those of mixed control before its
// integral action (27 entries) start the integral from 0.
void FixPressQuasistatic::restart(char *buf)
{
  const auto *state = reinterpret_cast<const double *>(buf);
  const double layout = state[RESTART_SIZE_ISOTROPIC - 1];
  if (layout != RESTART_SIZE && layout != RESTART_SIZE_ISOTROPIC && layout != RESTART_SIZE_NO_INTEGRAL)
    error->all(FLERR, "fix press/quasistatic: restart data of an unknown layout");
  const int size = static_cast<int>(layout);
  for (int k = 0; k < size; k++)
    if (!std::isfinite(state[k]))
      error->all(FLERR, "fix press/quasistatic: the restart file holds a non-finite cell state (entry {} is {})", k,
                 state[k]);
  for (int k = 0; k < 3; k++) {
    strain_rate[k] = state[k];
    box_rate[k] = state[3 + k];
  }
  spin_releases = static_cast<bigint>(state[6]);
  network.carrying = state[7] != 0.0;
  network_losses = static_cast<bigint>(state[8]);
  for (int k = 0; k < 3; k++) {
    control_stress[k] = state[9 + k];
    control_stiffness[k] = state[12 + k];
  }
  control_step = static_cast<bigint>(state[15]);
  if (size == RESTART_SIZE_ISOTROPIC) return;
  for (int k = 0; k < 3; k++) {
    if (!origin_here) {
      reference_length[k] = state[17 + k];
      shear_strain[k] = state[20 + k];
    }
    shear_rate[k] = state[23 + k];
  }
  flips = static_cast<bigint>(state[26]);
  if (size == RESTART_SIZE_NO_INTEGRAL) return;
  for (int k = 0; k < 3; k++) error_integral[k] = state[27 + k];
}

// fix_modify ID origin here: the strains count from the cell as it is now (a stress path's start).
int FixPressQuasistatic::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "origin") != 0) return 0;
  if (narg < 2 || strcmp(arg[1], "here") != 0)
    error->all(FLERR, "fix_modify {} origin: expected 'fix_modify {} origin here'", id, id);
  for (int k = 0; k < 3; k++) {
    reference_length[k] = domain->prd[k];
    shear_strain[k] = 0.0;
  }
  return 2;
}
