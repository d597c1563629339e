// SPDX-License-Identifier: GPL-2.0-only
// ISOPACK_BATCH_CLONES: the CPU builds of a vectorised loop (GCC's target_clones), for the pair style's
// batch loop and near-pair check and the cell fix's reductions over the atoms. Dispatched at load
// time on the CPU (ifunc): SSE2 (any x86-64), AVX2 (x86-64-v3), AVX-512 (x86-64-v4).
// -DISOPACK_NO_BATCH_CLONES builds only the one of the compiler flags. No LAMMPS dependency.
#ifndef ISOPACK_CPU_CLONES_H
#define ISOPACK_CPU_CLONES_H

#if !defined(ISOPACK_NO_BATCH_CLONES) && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__)
#define ISOPACK_BATCH_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define ISOPACK_BATCH_CLONES
#endif

#endif
