// SPDX-License-Identifier: GPL-2.0-only
// The columns of compute contact/local's local array (0-based here; c_ID[i] counts from 1) by name:
// the compute fills them (compute_contact_local.cpp), the tests read them (tests/lammps/contact_rows.h),
// the decks name them with lammps-inputs/contact_outputs.lmp (`variable contact_NAME string INDEX`,
// checked against this table by the test ComputeContactLocal.OutputNamesFileIsTheComputes), and the
// names are the columns of the contact dumps (record_files.lmp's colname, doc/data-formats.md) that
// the analysis reads (readers.CONTACT_REQUIRED).
//
// Pure, no LAMMPS dependency.
#ifndef ISOPACK_CONTACT_OUTPUTS_H
#define ISOPACK_CONTACT_OUTPUTS_H

namespace isopack {
namespace contact_output {

enum Column {
  ID1,        // atom ID of the first grain
  ID2,        // of the second
  N,          // elastic normal force
  NV,         // viscous normal force, signed along n
  TX,         // tangential force on ID1
  TY,
  TZ,
  RATIO,      // |T| / N (0 without normal force)
  H,          // overlap
  NX,         // unit normal, from ID2 to ID1
  NY,
  NZ,
  SLIDING,    // 1 when the contact slides
  COUNT
};

struct Name {
  int index;           // 1-based, as in c_ID[index]
  const char *name;    // contact_<name> in lammps-inputs/contact_outputs.lmp, the dump's column name
};

inline constexpr Name NAMES[COUNT] = {{ID1 + 1, "batom1"}, {ID2 + 1, "batom2"}, {N + 1, "N"},     {NV + 1, "Nv"},
                                      {TX + 1, "Tx"},   {TY + 1, "Ty"},   {TZ + 1, "Tz"},   {RATIO + 1, "ratio"},
                                      {H + 1, "h"},     {NX + 1, "nx"},   {NY + 1, "ny"},   {NZ + 1, "nz"},
                                      {SLIDING + 1, "sliding"}};

}    // namespace contact_output
}    // namespace isopack

#endif
