// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: the force-carrying contacts of a group, as the measurement computes count them
   (doc/model.md section 6, doc/compute_packing.md): the contact records of pair gran/hertz/mindlin
   counted on this rank whose two grains are in the group, and the force threshold that
   isopack::force_carrying (packing_metrics.h) compares their N with, set by the keywords
   `threshold F` or `pressure P|v_name`, or 1e-4 P a^2 with P measured from the records.
   compute packing and compute contact/fabric hold one each, so both count the same contacts.
------------------------------------------------------------------------- */

#ifndef ISOPACK_FORCE_CARRYING_CONTACTS_H
#define ISOPACK_FORCE_CARRYING_CONTACTS_H

#include "pointers.h"

#include "packing_metrics.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairGranHertzMindlin;

class ForceCarryingContacts : protected Pointers {
 public:
  // style: the compute's style name, for messages ("packing", "contact/fabric")
  ForceCarryingContacts(LAMMPS *, const std::string &style);
  // the compute's keywords, from arg[first]: threshold F | pressure P|v_name
  void parse(int narg, char **arg, int first);
  // finds the pair style and asks it to record contacts for the compute compute_id
  void init(const std::string &compute_id);
  // The group's contacts on this rank (each physical contact on one rank) and the threshold
  // (collective: every rank calls it). Invalidates earlier samples().
  void select(int groupbit);

  PairGranHertzMindlin *pair() const { return pair_style; }
  const std::vector<isopack::ContactSample> &samples() const { return contact_samples; }
  // the index in pair()->contact_records() of each sample
  const std::vector<int> &record_index() const { return sample_records; }
  double threshold() const { return force_threshold; }
  bool carries_force(size_t sample) const { return isopack::force_carrying(contact_samples[sample], force_threshold); }
  double kinetic_virial(int i) const;    // m |v|^2 of atom i, energy units

 private:
  enum ThresholdMode { DEFAULT_THRESHOLD, ABSOLUTE_THRESHOLD, GIVEN_PRESSURE };
  std::string style;
  std::string usage;
  ThresholdMode threshold_mode;
  double absolute_threshold;
  double given_pressure;            // pressure keyword with a number
  std::string pressure_variable;    // pressure keyword with v_name
  int pressure_variable_index;
  PairGranHertzMindlin *pair_style;
  int groupbit;
  std::vector<isopack::ContactSample> contact_samples;
  std::vector<int> sample_records;
  double force_threshold;

  bool in_group(int i) const;
  void set_threshold_mode(ThresholdMode mode);
  void select_records();
  double measured_threshold() const;
};

}    // namespace LAMMPS_NS

#endif
