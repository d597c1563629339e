// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: fix relax/quasistatic (doc/fix_relax_quasistatic.md)
   Relaxation schemes for the stored velocities and spins (the motion relative to the cell's affine
   field under fix press/quasistatic): paper (nothing), drag, fire, cundall. The schemes' state and
   per-grain updates are in relaxation.h; this class is the LAMMPS bookkeeping: arguments, the
   loops over the group, reductions over ranks, the time step FIRE asks for, output.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(relax/quasistatic,FixRelaxQuasistatic);
// clang-format on
#else

#ifndef ISOPACK_FIX_RELAX_QUASISTATIC_H
#define ISOPACK_FIX_RELAX_QUASISTATIC_H

#include "fix.h"

#include "relaxation.h"

#include <string>

namespace LAMMPS_NS {

class FixRelaxQuasistatic : public Fix {
 public:
  FixRelaxQuasistatic(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;

  static constexpr int VECTOR_SIZE = 5;

 private:
  isopack::RelaxScheme scheme;
  double strength;                  // drag: rate x contact time; cundall: coefficient
  isopack::FireParameters fire_parameters;
  isopack::FireState fire;
  bool fire_running;                // FIRE's state is live (the gate was open at the last step)

  // the binary contact duration (drag's unit of time): a number or an equal-style variable
  double contact_time;
  std::string contact_variable;
  int contact_index;
  // the scheme acts only on steps where this equal-style variable is nonzero ("" : every step)
  std::string gate_variable;
  int gate_index;

  double start_dt;                  // the time step at set-up, restored after the run
  double last_gate;
  bigint applied_steps;             // steps at which the scheme acted
  bigint fire_stops;                // FIRE's steps with P <= 0 (velocities and spins set to zero)

  class KeywordParser;    // the constructor's arguments (fix_relax_quasistatic_settings.cpp)
  bool gate_open();
  void apply_drag();
  void apply_cundall();
  void apply_fire();
  void set_time_step(double dt);
  double variable_value(int index, const std::string &name, const char *keyword);
};

}    // namespace LAMMPS_NS

#endif
#endif
