// SPDX-License-Identifier: GPL-2.0-only
// S(k) of n random points: the CIC + FFTW estimate of compute structure/factor against the direct
// sum over particles, same modes and bins. Prints times, their ratio and the largest deviation.
// Build and run: bench/structure_factor.sh [n] [M]
#include "structure_factor.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

int main(int argc, char **argv)
{
  const int n = argc > 1 ? std::atoi(argv[1]) : 4000;
  const int m = argc > 2 ? std::atoi(argv[2]) : 64;
  const double length = std::cbrt(n * M_PI / 6.0 / 0.64);    // unit diameters at Phi = 0.64
  const std::array<double, 3> box = {length, length, length};
  std::mt19937 random(1);
  std::uniform_real_distribution<double> u(0.0, length);
  std::vector<std::array<double, 3>> x(n);
  for (auto &p : x) p = {u(random), u(random), u(random)};
  const double kmax = 0.5 * isopack::nyquist_wavenumber(m, box);
  const int nbins = 20;
  using clock = std::chrono::steady_clock;

  const auto t0 = clock::now();
  isopack::CicGrid grid(m);
  for (const auto &p : x) grid.add_point({p[0] / length, p[1] / length, p[2] / length});
  const auto gridded = isopack::gridded_structure_factor(grid, box, kmax, nbins);
  const auto t1 = clock::now();
  const auto direct = isopack::direct_structure_factor(x, box, kmax, nbins);
  const auto t2 = clock::now();

  double worst = 0.0, modes = 0.0;
  for (int b = 0; b < nbins; ++b) {
    modes += direct[b][2];
    if (direct[b][2] > 0) worst = std::max(worst, std::fabs(gridded[b][1] - direct[b][1]));
  }
  const double grid_s = std::chrono::duration<double>(t1 - t0).count();
  const double direct_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf("n = %d, M = %d, kmax = half Nyquist, %.0f modes in %d bins\n", n, m, modes, nbins);
  std::printf("gridded (CIC + FFTW): %.4f s   direct sum: %.4f s   direct/gridded = %.1f\n", grid_s, direct_s,
              direct_s / grid_s);
  std::printf("largest |S_gridded - S_direct| over bins: %.2e\n", worst);
  return 0;
}
