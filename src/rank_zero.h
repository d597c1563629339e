// SPDX-License-Identifier: GPL-2.0-only
/* ----------------------------------------------------------------------
   IsoPack: rank 0 decides, every rank takes its decision. The commands and fixes that read or write
   files do so on rank 0 and stop every rank with its message (error->all), never rank 0 alone.
------------------------------------------------------------------------- */

#ifndef ISOPACK_RANK_ZERO_H
#define ISOPACK_RANK_ZERO_H

#include <mpi.h>

#include <string>

namespace isopack {

// Rank 0's `text`, on every rank of `world`.
inline std::string rank_zero_text(MPI_Comm world, std::string text)
{
  int length = static_cast<int>(text.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, world);
  text.resize(length);
  if (length) MPI_Bcast(&text[0], length, MPI_CHAR, 0, world);
  return text;
}

}    // namespace isopack

#endif
