// SPDX-License-Identifier: GPL-2.0-only
// The rows of compute contact/local (doc/compute_contact_local.md) from every rank, on every rank:
// the contacts as a test sums them itself, independently of the computes that read the records.
#ifndef ISOPACK_TEST_CONTACT_ROWS_H
#define ISOPACK_TEST_CONTACT_ROWS_H

#include "lammps_session.h"

#include <array>
#include <string>
#include <vector>

namespace isopack_test {

// the columns of compute contact/local, 0-based
enum ContactColumn { ID1, ID2, N, NV, TX, TY, TZ, RATIO, H, NX, NY, NZ, SLIDING, COLUMNS };
using ContactRow = std::array<double, COLUMNS>;

// compute_local() of the compute `id` (a contact/local), gathered over the ranks.
std::vector<ContactRow> contact_rows(LammpsSession &s, const std::string &id);

}    // namespace isopack_test

#endif
