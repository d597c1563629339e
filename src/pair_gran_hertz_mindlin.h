// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: pair style gran/hertz/mindlin (doc/pair_gran_hertz_mindlin.md)
   The contact law itself is in contact_law.h; this class is the LAMMPS bookkeeping, in
   pair_gran_hertz_mindlin.cpp (plumbing), _coefficients.cpp (per-type coefficients), _batched.cpp,
   _scalar.cpp and _near.cpp (its loops).
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(gran/hertz/mindlin,PairGranHertzMindlin);
// clang-format on
#else

#ifndef ISOPACK_PAIR_GRAN_HERTZ_MINDLIN_H
#define ISOPACK_PAIR_GRAN_HERTZ_MINDLIN_H

#include "pair.h"

#include "contact_law.h"
#include "contact_record.h"
#include "contact_virial.h"

#include <memory>
#include <string>
#include <vector>

namespace isopack {
struct AffineStiffnessSums;    // cell_controller.h
struct BatchParameters;        // contact_batch.h
struct ContactBatch;
}    // namespace isopack

namespace LAMMPS_NS {

class FixNeighHistory;

class PairGranHertzMindlin : public Pair {
 public:
  PairGranHertzMindlin(class LAMMPS *);
  ~PairGranHertzMindlin() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void reset_dt() override;
  void transfer_history(double *, double *, int, int) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // ---- measurement interface (compute packing, compute contact/local) ----
  // A compute calls this in its init() with its ID and sets its timeflag. The contacts are then
  // recorded at every set-up evaluation, at the last step of a run and at the steps that compute is due (LAMMPS's
  // addstep/matchstep, which thermo, dumps, fix ave/*, fix halt, ... use); other steps take the
  // batched loop, which keeps no records.
  void request_contact_records(const std::string &compute_id);
  const std::vector<isopack::ContactRecord> &contact_records() const { return records; }
  // An error, naming `reader` and what to do, when the records are not those of the current step.
  void require_current_records(const std::string &reader) const;
  const isopack::ContactCoefficients &coefficients(int itype, int jtype) const
  {
    return contact_coeffs[itype][jtype];
  }
  // fix press/quasistatic calls this in its init(): every force evaluation then also sums what the
  // cell's affine stiffness needs, instead of the fix looping over the pairs again.
  void request_stiffness_sums();
  // The sums of the force evaluation of `step` on this rank (each contact once), or nullptr.
  const isopack::AffineStiffnessSums *stiffness_sums_of_step(bigint step) const
  {
    return sum_stiffness && stiffness_sums_timestep == step ? stiffness_sums.get() : nullptr;
  }
  double youngs_modulus(int type) const { return youngs_pair[type][type]; }
  double poisson_ratio(int type) const { return poisson_pair[type][type]; }
  // The energy lost in the dashpots and by sliding since the style was created (`dissipation yes`),
  // which closes the energy balance E(t) + dissipated = E(0), is `compute ID all pair
  // gran/hertz/mindlin` (c_ID[1], summed over the ranks) and extract("dissipated_energy") (this rank).

  static constexpr int HISTORY_SIZE = isopack::TangentialHistory::size;

 protected:
  isopack::LawOptions options;
  int affine_flag;    // add the affine relative velocity L r (unless fix deform remaps velocities)

  // as given by pair_coeff, for I <= J; I I entries are the material of type I
  double **youngs_pair, **poisson_pair, **mu_pair, **zeta_pair;
  isopack::ContactCoefficients **contact_coeffs;    // mixed, for every type pair, set by init_one()

  double dt;
  double *maxrad;    // largest radius of each type, for the cutoff
  FixNeighHistory *fix_history;

  double local_dissipation;    // this rank's share, each contact counted once
  std::vector<std::string> record_requesters;    // IDs of the computes that read the records
  bool recording;                                // this force evaluation records its contacts
  std::vector<isopack::ContactRecord> records;
  bigint records_timestep;
  bool sum_stiffness;
  std::unique_ptr<isopack::AffineStiffnessSums> stiffness_sums;
  bigint stiffness_sums_timestep;
  // Made on the first batched step only: set-up runs and recording runs never need it.
  std::unique_ptr<isopack::ContactBatch> batch;
  std::unique_ptr<isopack::BatchParameters> batch_parameters;
  // The pairs of the neighbour list that may touch, flattened (update_near_pairs()).
  struct NearPairs {
    // The atoms of each pair; its contact flag and history are held here, in the same order, from
    // when the pairs are made until hand_back_history() copies them to their slots in fix
    // NEIGH_HISTORY's pages: the walk reads and writes dense arrays, in order, and not those pages,
    // which also hold every pair of LAMMPS's list that is not near (0.9 ns per atom-step, bench/README.md, round 6).
    struct Pair {
      int i, j;
    };
    struct Slot {
      int *touch;
      double *history;
    };
    std::vector<Pair> pairs;
    std::vector<int> touch;
    std::vector<double> history;         // HISTORY_SIZE per pair
    std::vector<Slot> slots;
    bool holding = false;                // touch and history are newer than their slots
    std::vector<double> positions;       // of the local and ghost atoms when made (unless the whole list)
    const class NeighList *source = nullptr;
    double margin = 0.0;                 // gap below which a pair is kept
    bool enabled = true;                 // pair_style keyword near
    // Every local and ghost atom of one radius and one mass when made (the batched loop's fast path);
    // radii and masses change only with the atoms, hence with LAMMPS's list, but under a fix adapt
    bool uniform_grains = false;
    double radius = 0.0, mass = 0.0;
    bool radii_may_change = false;       // a fix adapt is defined: the whole list, radii read each step
    int evaluations = 0;                 // force evaluations since made
  } near_pairs;

  // the global virial, summed over the contacts where LAMMPS asks for its F.r sum (contact_virial.h)
  bool sum_contact_virial = false;
  isopack::ContactVirial contact_virial;
  tagint coincident[2] = {0, 0};    // the first pair of grains at distance 0 in this evaluation (tags)

  static std::string coefficient_problem(double youngs, double poisson, double mu, double zeta);
  void note_coincident(int i, int j);
  void check_coincident();
  bool contact_records_wanted() const;
  void allocate();
  void deallocate();
  void compute_batched(int eflag, const double *gradient, bool affine);
  void compute_scalar(int eflag, const double *gradient, bool affine, bool advance);
  void update_near_pairs();
  void make_near_pairs(bool list_rebuilt);

 public:
  // The near pairs' contact flags and history to fix NEIGH_HISTORY's arrays, which LAMMPS's list
  // may then replace: the pairs are made again at the next evaluation. The history fix
  // (fix_neigh_history_gran_hertz_mindlin.h) calls it before it reads them.
  void hand_back_history();

 protected:
  void note_uniform_grains();
  template <bool uniform_grains, class Touching> void for_each_touching_pair(Touching &&touching);
  bool uniform_coefficients() const;
  template <bool uniform_grains> int gather_touching_pairs(int eflag);
  void flush_batch(int count, int eflag);
  void tally_batch_entry(int k, int eflag);
  void mix_coefficients(int i, int j);
  void affine_gradient(double *gradient) const;
  void record_contact(int i, int j, const tagint *tag, bool counted,
                      const isopack::ContactState &state, const isopack::ContactForce &contact, double energy);
};

}    // namespace LAMMPS_NS

#endif
#endif
