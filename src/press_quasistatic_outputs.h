// SPDX-License-Identifier: GPL-2.0-only
// The outputs of fix press/quasistatic (its global vector, 1-based as in f_ID[i]), named once:
// the fix's compute_vector(), the tests, and lammps-inputs/cell_outputs.lmp (LAMMPS variables
// cell_NAME for the decks, bench/ and analysis/isopack_analysis/progress.py), which the test
// PressQuasistatic.OutputNamesFileIsTheFixs checks against this table (doc/fix_press_quasistatic.md).
//
// Pure, no LAMMPS dependency.
#ifndef ISOPACK_PRESS_QUASISTATIC_OUTPUTS_H
#define ISOPACK_PRESS_QUASISTATIC_OUTPUTS_H

namespace isopack {
namespace press_output {

enum Index {
  SIGMA1 = 1, SIGMA2, SIGMA3,         // stress (eq. 5), compression positive
  RATE1, RATE2, RATE3,                // strain rates of the last step
  INERTIA,                            // inertia number of the fastest axis
  FORCE,                              // largest force coordinate / (P a^2)
  MOMENT,                             // largest moment coordinate / (P a^3)
  STRESS_ERROR,                       // largest relative stress error
  ENERGY,                             // kinetic energy per grain / (P a^3)
  PHI,                                // solid fraction of the group
  SPIN_RELEASES,                      // spin releases so far
  COORDINATION,                       // z = 2 N_c / n over the group
  ROTATIONAL_ENERGY,                  // rotational part of ENERGY
  NETWORK_LOSSES,                     // losses of the contact network so far
  STIFFNESS1, STIFFNESS2, STIFFNESS3, // affine stiffnesses of the cell law
  SIGMA_YZ, SIGMA_XZ, SIGMA_XY,       // off-diagonal stress (eq. 5), as LAMMPS's pressure tensor
  STRAIN1, STRAIN2, STRAIN3,          // -ln(L / L_0), compression positive, since the origin
  VOLUMETRIC_STRAIN,                  // strain1 + strain2 + strain3
  GAMMA_YZ, GAMMA_XZ, GAMMA_XY,       // cumulative shear strains, integral of L_ab dt
  RATE_YZ, RATE_XZ, RATE_XY,          // shear rates L_ab of the last step
  PREF,                               // P_ref, the pressure unit of the rates and the test
  FLIPS,                              // flips of the tilted cell so far
  COUNT = FLIPS
};

struct Name {
  int index;
  const char *name;    // cell_<name> in lammps-inputs/cell_outputs.lmp
};

inline constexpr Name NAMES[COUNT] = {
    {SIGMA1, "sigma1"}, {SIGMA2, "sigma2"}, {SIGMA3, "sigma3"}, {RATE1, "rate1"}, {RATE2, "rate2"},
    {RATE3, "rate3"}, {INERTIA, "inertia"}, {FORCE, "force"}, {MOMENT, "moment"},
    {STRESS_ERROR, "stress_error"}, {ENERGY, "energy"}, {PHI, "phi"}, {SPIN_RELEASES, "spin_releases"},
    {COORDINATION, "z"}, {ROTATIONAL_ENERGY, "rotational_energy"}, {NETWORK_LOSSES, "network_losses"},
    {STIFFNESS1, "stiffness1"}, {STIFFNESS2, "stiffness2"}, {STIFFNESS3, "stiffness3"},
    {SIGMA_YZ, "sigma_yz"}, {SIGMA_XZ, "sigma_xz"}, {SIGMA_XY, "sigma_xy"}, {STRAIN1, "strain1"},
    {STRAIN2, "strain2"}, {STRAIN3, "strain3"}, {VOLUMETRIC_STRAIN, "strain_v"}, {GAMMA_YZ, "gamma_yz"},
    {GAMMA_XZ, "gamma_xz"}, {GAMMA_XY, "gamma_xy"}, {RATE_YZ, "rate_yz"}, {RATE_XZ, "rate_xz"},
    {RATE_XY, "rate_xy"}, {PREF, "pref"}, {FLIPS, "flips"}};

}    // namespace press_output
}    // namespace isopack

#endif
