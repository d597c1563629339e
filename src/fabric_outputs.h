// SPDX-License-Identifier: GPL-2.0-only
// The outputs of compute contact/fabric (its global vector, 1-based as in c_ID[i]), named once: the
// compute's compute_vector(), the tests, analysis/isopack_analysis/fabric.py (the same names as the
// keys of its dict) and lammps-inputs/fabric_outputs.lmp (LAMMPS variables fabric_NAME for the
// decks), which the test ComputeContactFabric.OutputNamesFileIsTheComputes checks against this table
// (doc/compute_contact_fabric.md).
//
// Three blocks of 7, one per class of force-carrying contacts (all, strong, weak): the fabric
// tensor's 6 components in LAMMPS's Voigt order, then its anisotropy; then two counts.
//
// Pure, no LAMMPS dependency.
#ifndef ISOPACK_FABRIC_OUTPUTS_H
#define ISOPACK_FABRIC_OUTPUTS_H

namespace isopack {
namespace fabric_output {

enum Index {
  XX = 1, YY, ZZ, YZ, XZ, XY, ANISOTROPY,                      // all force-carrying contacts
  STRONG_XX, STRONG_YY, STRONG_ZZ, STRONG_YZ, STRONG_XZ, STRONG_XY, STRONG_ANISOTROPY,    // N > <N>
  WEAK_XX, WEAK_YY, WEAK_ZZ, WEAK_YZ, WEAK_XZ, WEAK_XY, WEAK_ANISOTROPY,                  // N <= <N>
  CONTACTS,                                                    // number of force-carrying contacts
  STRONG_CONTACTS,                                             // those with N > <N>
  COUNT = STRONG_CONTACTS
};

// The block of a class starts at 1 + BLOCK * class: components, then the anisotropy.
constexpr int BLOCK = 7;
static_assert(STRONG_XX == XX + BLOCK && WEAK_XX == XX + 2 * BLOCK && CONTACTS == XX + 3 * BLOCK,
              "one block of 7 per class");

struct Name {
  int index;
  const char *name;    // fabric_<name> in lammps-inputs/fabric_outputs.lmp
};

inline constexpr Name NAMES[COUNT] = {
    {XX, "xx"}, {YY, "yy"}, {ZZ, "zz"}, {YZ, "yz"}, {XZ, "xz"}, {XY, "xy"}, {ANISOTROPY, "anisotropy"},
    {STRONG_XX, "strong_xx"}, {STRONG_YY, "strong_yy"}, {STRONG_ZZ, "strong_zz"}, {STRONG_YZ, "strong_yz"},
    {STRONG_XZ, "strong_xz"}, {STRONG_XY, "strong_xy"}, {STRONG_ANISOTROPY, "strong_anisotropy"},
    {WEAK_XX, "weak_xx"}, {WEAK_YY, "weak_yy"}, {WEAK_ZZ, "weak_zz"}, {WEAK_YZ, "weak_yz"},
    {WEAK_XZ, "weak_xz"}, {WEAK_XY, "weak_xy"}, {WEAK_ANISOTROPY, "weak_anisotropy"},
    {CONTACTS, "contacts"}, {STRONG_CONTACTS, "strong_contacts"}};

}    // namespace fabric_output
}    // namespace isopack

#endif
