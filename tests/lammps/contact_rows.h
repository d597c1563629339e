// SPDX-License-Identifier: GPL-2.0-only
// The rows of compute contact/local (doc/compute_contact_local.md) from every rank, on every rank:
// the contacts as a test sums them itself, independently of the computes that read the records.
#ifndef ISOPACK_TEST_CONTACT_ROWS_H
#define ISOPACK_TEST_CONTACT_ROWS_H

#include "contact_outputs.h"
#include "lammps_session.h"

#include <array>
#include <string>
#include <vector>

namespace isopack_test {

// the columns of compute contact/local, 0-based: the compute's own names (contact_outputs.h)
namespace column = isopack::contact_output;
using column::ID1, column::ID2, column::N, column::NV, column::TX, column::TY, column::TZ, column::RATIO, column::H,
    column::NX, column::NY, column::NZ, column::SLIDING;
constexpr int COLUMNS = column::COUNT;
using ContactRow = std::array<double, COLUMNS>;

// compute_local() of the compute `id` (a contact/local), gathered over the ranks.
std::vector<ContactRow> contact_rows(LammpsSession &s, const std::string &id);

}    // namespace isopack_test

#endif
