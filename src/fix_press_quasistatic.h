// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: fix press/quasistatic (doc/fix_press_quasistatic.md)
   A stress-controlled periodic cell with the equilibrium test of Agnolin & Roux (paper II, III A).
   The cell law is in cell_controller.h, the test in equilibrium_test.h; this class is the LAMMPS
   bookkeeping: stresses, remapping, reductions over ranks, restart, output.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(press/quasistatic,FixPressQuasistatic);
// clang-format on
#else

#ifndef ISOPACK_FIX_PRESS_QUASISTATIC_H
#define ISOPACK_FIX_PRESS_QUASISTATIC_H

#include "fix.h"

#include "affine_remap.h"
#include "cell_controller.h"
#include "equilibrium_test.h"
#include "step_grain_sums.h"
#include "sphere_verlet.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixPressQuasistatic : public Fix {
 public:
  FixPressQuasistatic(class LAMMPS *, int, char **);
  ~FixPressQuasistatic() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_integrate() override;
  void pre_exchange() override;
  void final_integrate() override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int modify_param(int, char **) override;

  static constexpr int VECTOR_SIZE = 34;    // press_output::COUNT (press_quasistatic_outputs.h)
  static constexpr int RESTART_SIZE = 30;
  static constexpr double DRIVEN_INTEGRAL = 64.0;    // c_i of a cell strained at a rate, unless the deck gives integral
  static constexpr int RESTART_SIZE_ISOTROPIC = 17;    // the layout written before mixed control
  static constexpr int RESTART_SIZE_NO_INTEGRAL = 27;  // mixed control before its integral action
  static constexpr const char *AXIS_NAME[3] = {"x", "y", "z"};
  static constexpr const char *TILT_NAME[3] = {"yz", "xz", "xy"};    // LAMMPS's Voigt order

 private:
  // A prescribed value: a constant or an equal-style variable (v_name).
  struct Setting {
    double value = 0.0;
    std::string variable;
    int index = -1;
  };
  isopack::AxisControl control[3];    // how each diagonal strain rate is set
  Setting targets[3];                 // Sigma_alpha, on stress-controlled axes
  Setting axis_inertia[3];            // the signed inertia number of a rate-controlled axis
  bool sheared[3];                    // tilts (yz, xz, xy) moved at an imposed rate; the others are held
  Setting shear_inertia[3];           // their signed inertia numbers
  Setting reference;                  // P_ref when no axis is stress-controlled
  bool reference_given;
  bool origin_here;                   // strains from the cell at creation, not from a restart file
  bool flip_enabled;                  // flip the cell when a tilt passes half a side
  bool integral_given;                // the deck set c_i (integral), else its default
  Setting imax;                       // I_max
  isopack::CellParameters cell;
  isopack::EquilibriumTolerances tolerances;
  bool release_spin;     // free-spin treatment (equilibrium_test.h)

  // integrate yes: the fix is the grains' integrator, fix nve/sphere's step in its own passes
  // (fix_press_quasistatic_integrate.cpp)
  bool integrate;
  bool fused_remap;    // the first half step and the remap in one pass (no other fix acts between them)
  bool fused_sums;     // the second half kick and the end-of-step sums in one pass (likewise)
  isopack::SphereKickFactors kick_factors;
  isopack::StepGrainSums kicked_sums;    // this rank's sums of the second half kick's pass
  bigint kicked_sums_step = -1;          // the step they are of (-1: none to use)

  std::string id_press;
  class Compute *pressure;
  class NeighList *list;
  class PairGranHertzMindlin *hertz_mindlin;    // the pair style when it sums the stiffness for us
  class Irregular *irregular;                   // migrates the atoms after a flip

  // group constants, set in setup()
  double mean_diameter, mean_mass;
  bigint grain_count;

  // state at the last measurement (end of a step, or setup)
  double target_now[3];
  double reference_now;    // P_ref of this step
  double stress[3], contact_stress[3];
  double shear_stress[3];    // sigma_yz, sigma_xz, sigma_xy (eq. 5, compression positive as LAMMPS's pressure)
  double stiffness[3];
  double strain_rate[3];
  double shear_rate[3];        // L_yz, L_xz, L_xy of the last step
  double reference_length[3];  // the cell's lengths at the origin of the strains
  double shear_strain[3];      // cumulative integral of L_yz, L_xz, L_xy dt since the origin
  double error_integral[3];    // the stress error's integral of the integral action (cell_controller.h)
  double tilt_rate[3];         // d(yz, xz, xy)/dt of the last step, published as domain->h_rate[3..5]
  bigint flips;
  // what the next cell step uses: the stress and stiffness at the end of step control_step
  double control_stress[3], control_stiffness[3];
  bigint control_step;
  double box_rate[3];    // dL/dt of the last step, published as domain->h_rate
  double coordination;
  double solid_fraction;
  double rotational_energy_ratio;
  isopack::EquilibriumReport report;
  isopack::NetworkWatch network;
  bigint spin_releases;
  bigint network_losses;
  // grains with a non-finite position, velocity, spin, force or torque at the last measurement
  static constexpr size_t NAMED_GRAINS = 5;
  std::vector<tagint> local_nonfinite;    // the first few IDs on this rank
  bigint nonfinite_grains = 0;            // all ranks
  int nonfinite_kinds_all = 0;            // bits: position, velocity, spin, force, torque

  class KeywordParser;    // the constructor's keywords (fix_press_quasistatic_settings.cpp)
  void check_integration_style();
  void plan_integration();
  void first_half_step(const isopack::AffineRemap *remap);
  void second_half_kick();
  void check_box();
  void check_controls();
  void check_finite();
  void check_time_step();
  void parse_setting(Setting &setting, const char *arg, const char *keyword);
  void parse_signed_setting(Setting &setting, const char *arg, const char *keyword);
  void bind_variable(Setting &setting, const char *keyword);
  double current(const Setting &setting, const char *keyword, bool positive);
  void update_targets();
  double mean_target() const;
  bool any_sheared() const;
  bool driven() const;
  double inertia_rate(double inertia) const;
  isopack::CellShape cell_shape() const;
  void apply_shape(const isopack::CellShape &shape);

  void measure();
  void keep_for_control();
  // What measure() sums over the atoms and the contacts, summed over the ranks by one reduction:
  // indices into the totals (fix_press_quasistatic_measure.cpp); the kinetic tensor is xx yy zz, then
  // yz xz xy (isopack::TiltIndex).
  enum StepSum {
    KINETIC = 0, CUBED_RADII = 6, TRANSLATIONAL, ROTATIONAL, MOMENTUM, MASS = MOMENTUM + 3, NONFINITE,
    STIFFNESS_WEIGHT, VIRIAL_WEIGHT = STIFFNESS_WEIGHT + 3, CONTACTS, STEP_SUMS
  };
  void reduce_step_sums(double *totals, double *largest);
  void sum_atoms(double *sums, double *largest, int &kinds);
  void measure_stress(const double *totals);
  void measure_contacts(const double *totals);
  template <class Overlapping> void for_each_overlapping_pair(Overlapping &&overlapping) const;
  isopack::AffineStiffnessSums sum_contacts() const;
  double count_group_contacts() const;
  isopack::PackingMeasurement measure_grains(const double *totals, const double *largest, double &translational_energy,
                                             double &rotational_energy);
  double release_spin_of_group();
  isopack::CellShape next_cell_shape();
  void remap_cell(const isopack::CellShape &shape, bool with_first_half_step);
  void remap_atoms(const isopack::AffineRemap &remap);
  void publish_box_rate();
  void flip_cell_if_needed();
};

}    // namespace LAMMPS_NS

#endif
#endif
