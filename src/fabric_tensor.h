// SPDX-License-Identifier: GPL-2.0-only
// The contact fabric tensor (doc/compute_contact_fabric.md): F = <n (x) n> over the force-carrying contacts
// (trace 1), its anisotropy a = sqrt(3/2 F':F') with F' = F - I/3 (|f - l| for F = diag(l, l, f)),
// and the same tensor over the strong (N > <N>) and the weak (N <= <N>) contacts, each normalised
// within its class. Which contacts carry force is packing_metrics.h's force_carrying(), applied by
// the caller: every function here takes force-carrying contacts only.
//
// Pure and header-only. The averages are built from additive sums, so a parallel caller adds the
// sums of its ranks (MPI_Allreduce) between the stages:
//   1. MeanForce over the force-carrying contacts, for <N>;
//   2. FabricSums of n (x) n per class, which needs the global <N>;
//   3. fabric_vector() turns the global sums into compute contact/fabric's vector (fabric_outputs.h).
// measure_fabric() runs the three stages on one process, for tests and serial use.
#ifndef ISOPACK_FABRIC_TENSOR_H
#define ISOPACK_FABRIC_TENSOR_H

#include "fabric_outputs.h"

#include <array>
#include <cmath>
#include <vector>

namespace isopack {

// A symmetric tensor in LAMMPS's Voigt order: xx yy zz yz xz xy.
using Voigt = std::array<double, 6>;
enum VoigtIndex { VXX, VYY, VZZ, VYZ, VXZ, VXY };

// F' : F' of the deviator F' = F - (tr F / 3) I; off-diagonal components count twice.
inline double deviator_square(const Voigt &f)
{
  const double mean = (f[VXX] + f[VYY] + f[VZZ]) / 3.0;
  double square = 0.0;
  for (int k = VXX; k <= VZZ; ++k) square += (f[k] - mean) * (f[k] - mean);
  for (int k = VYZ; k <= VXY; ++k) square += 2.0 * f[k] * f[k];
  return square;
}

// a = sqrt(3/2 F':F'): 0 for an isotropic fabric, 1 when every contact is along one axis.
inline double anisotropy(const Voigt &f)
{
  return std::sqrt(1.5 * deviator_square(f));
}

// Stage 1: count and sum of N over the force-carrying contacts.
struct MeanForce {
  enum { count, force, size };
  std::array<double, size> value{};
  void add(double normal_force)
  {
    value[count] += 1.0;
    value[force] += normal_force;
  }
  double mean() const { return value[count] > 0.0 ? value[force] / value[count] : 0.0; }
};

// Stage 2: per class, the number of contacts and the sums of n (x) n, in one flat array (one
// reduction). A contact adds to ALL and to STRONG or WEAK.
struct FabricSums {
  enum Class { ALL, STRONG, WEAK, CLASSES };
  static constexpr int PER_CLASS = 7;    // count, then the 6 Voigt sums
  static constexpr int size = CLASSES * PER_CLASS;
  std::array<double, size> value{};

  // n: unit normal of a force-carrying contact; strong when its N is above the global <N>.
  void add(const double n[3], double normal_force, double mean_force)
  {
    add_to(ALL, n);
    add_to(normal_force > mean_force ? STRONG : WEAK, n);
  }
  double count(Class c) const { return value[c * PER_CLASS]; }
  // <n (x) n> over the class, trace 1; zero for an empty class.
  Voigt fabric(Class c) const
  {
    Voigt f{};
    const double n = count(c);
    if (n <= 0.0) return f;
    for (int k = 0; k < 6; ++k) f[k] = value[c * PER_CLASS + 1 + k] / n;
    return f;
  }

 private:
  void add_to(Class c, const double n[3])
  {
    double *sum = &value[c * PER_CLASS];
    sum[0] += 1.0;
    sum[1 + VXX] += n[0] * n[0];
    sum[1 + VYY] += n[1] * n[1];
    sum[1 + VZZ] += n[2] * n[2];
    sum[1 + VYZ] += n[1] * n[2];
    sum[1 + VXZ] += n[0] * n[2];
    sum[1 + VXY] += n[0] * n[1];
  }
};

// compute fabric's global vector; entry k (1-based, fabric_outputs.h) is value[k - 1].
struct FabricVector {
  std::array<double, fabric_output::COUNT> value{};
  double operator[](fabric_output::Index k) const { return value[k - 1]; }
};

// Stage 3: the blocks of fabric_outputs.h, one per class, then the counts.
inline FabricVector fabric_vector(const FabricSums &sums)
{
  using namespace fabric_output;
  FabricVector out;
  for (int c = FabricSums::ALL; c < FabricSums::CLASSES; ++c) {
    const Voigt f = sums.fabric(static_cast<FabricSums::Class>(c));
    const int first = XX - 1 + BLOCK * c;
    for (int k = 0; k < 6; ++k) out.value[first + k] = f[k];
    out.value[first + 6] = anisotropy(f);
  }
  out.value[CONTACTS - 1] = sums.count(FabricSums::ALL);
  out.value[STRONG_CONTACTS - 1] = sums.count(FabricSums::STRONG);
  return out;
}

// Serial driver: the unit normals and elastic normal forces of the force-carrying contacts.
inline FabricVector measure_fabric(const std::vector<std::array<double, 3>> &normals,
                                   const std::vector<double> &normal_forces)
{
  MeanForce mean;
  for (double n : normal_forces) mean.add(n);
  FabricSums sums;
  for (size_t k = 0; k < normals.size(); ++k) sums.add(normals[k].data(), normal_forces[k], mean.mean());
  return fabric_vector(sums);
}

}    // namespace isopack

#endif
