// SPDX-License-Identifier: GPL-2.0-only
#include "contact_rows.h"

#include "compute.h"
#include "modify.h"

namespace isopack_test {

std::vector<ContactRow> contact_rows(LammpsSession &s, const std::string &id)
{
  auto *compute = s.lmp->modify->get_compute_by_id(id);
  compute->compute_local();
  std::vector<double> mine;
  for (int r = 0; r < compute->size_local_rows; ++r)
    for (int c = 0; c < COLUMNS; ++c) mine.push_back(compute->array_local[r][c]);
  const int nprocs = s.nprocs();
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, s.lmp->world);
  for (int p = 1; p < nprocs; ++p) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<double> all(offsets[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                 s.lmp->world);
  std::vector<ContactRow> rows(all.size() / COLUMNS);
  for (size_t r = 0; r < rows.size(); ++r)
    for (int c = 0; c < COLUMNS; ++c) rows[r][c] = all[r * COLUMNS + c];
  return rows;
}

}    // namespace isopack_test
