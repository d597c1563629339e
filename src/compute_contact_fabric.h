// SPDX-License-Identifier: GPL-2.0-only
/* -*- c++ -*- ----------------------------------------------------------
   IsoPack: compute contact/fabric (doc/compute_contact_fabric.md)
   The tensor itself is in fabric_tensor.h, the names of the vector in fabric_outputs.h; the
   force-carrying contacts and the threshold keywords are compute packing's
   (force_carrying_contacts.h). This class sums over the contacts of its rank and reduces.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(contact/fabric,ComputeContactFabric);
// clang-format on
#else

#ifndef ISOPACK_COMPUTE_CONTACT_FABRIC_H
#define ISOPACK_COMPUTE_CONTACT_FABRIC_H

#include "compute.h"

#include "fabric_tensor.h"
#include "force_carrying_contacts.h"

namespace LAMMPS_NS {

class ComputeContactFabric : public Compute {
 public:
  ComputeContactFabric(class LAMMPS *, int, char **);
  ~ComputeContactFabric() override;
  void init() override;
  void compute_vector() override;

 private:
  ForceCarryingContacts contacts;

  double mean_carrying_force();
  isopack::FabricSums class_sums(double mean_force);
};

}    // namespace LAMMPS_NS

#endif
#endif
