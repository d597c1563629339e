// SPDX-License-Identifier: GPL-2.0-only
// Structure factor S(k) = |sum_j exp(-i k.x_j)|^2 / n of points in a periodic orthogonal cell,
// spherically averaged in bins of |k| (doc/compute_structure_factor.md).
//
// Gridded estimate: each point is spread over the 8 nodes of its cell of an M^3 grid (cloud in
// cell, CIC), the grid is Fourier transformed (FFTW), and for every mode k of the cell
//   S(k) = 1 + (|rho_g(k)|^2 - self(k)) / (n W(k)^2),
// where W(k) = prod_a sinc^2(k_a H_a / 2) is the CIC window (its Fourier transform) and self(k) is
// the exact sum over points of the squared transform of each point's own CIC weights. The pair
// terms are deconvolved by W^2; the self term, which is 1 in S for point particles, is removed
// exactly rather than deconvolved, so that an ideal gas gives S = 1 without the aliasing bias of
// the self term. What remains is the aliasing of the pair terms, O((k H)^2) relative, small for
// k well below the Nyquist wavenumber pi/H.
//
// The direct sum over points (direct_structure_factor) is the reference the tests compare with.
//
// Header-only, no LAMMPS dependency; needs FFTW3 (double precision, -lfftw3).
#ifndef ISOPACK_STRUCTURE_FACTOR_H
#define ISOPACK_STRUCTURE_FACTOR_H

#include <fftw3.h>

#include <array>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

namespace isopack {

// Modes k = 2 pi (m_x/L_x, m_y/L_y, m_z/L_z), binned in |k| over [0, kmax) in nbins bins.
struct StructureFactorBins {
  double kmax;
  int nbins;
  std::vector<double> k_sum, s_sum, modes;

  StructureFactorBins(double kmax_, int nbins_) :
      kmax(kmax_), nbins(nbins_), k_sum(nbins_, 0.0), s_sum(nbins_, 0.0), modes(nbins_, 0.0)
  {
  }
  void add_mode(double k, double s)
  {
    if (k <= 0.0 || k >= kmax) return;
    int bin = static_cast<int>(k / kmax * nbins);
    if (bin >= nbins) bin = nbins - 1;
    k_sum[bin] += k;
    s_sum[bin] += s;
    modes[bin] += 1.0;
  }
  // Rows (mean |k| of the modes in the bin, mean S, number of modes); an empty bin gives its centre,
  // S = 0 and 0 modes.
  std::vector<std::array<double, 3>> rows() const
  {
    std::vector<std::array<double, 3>> out(nbins);
    for (int b = 0; b < nbins; ++b) {
      if (modes[b] > 0.0)
        out[b] = {k_sum[b] / modes[b], s_sum[b] / modes[b], modes[b]};
      else
        out[b] = {(b + 0.5) * kmax / nbins, 0.0, 0.0};
    }
    return out;
  }
};

// Mode number m of FFT index `index` on a grid of m_grid points, in (-M/2, M/2); the Nyquist index
// M/2 (whose sign is ambiguous) gives `nyquist`.
constexpr int nyquist_mode = 1 << 30;
inline int mode_number(int index, int m_grid)
{
  if (2 * index == m_grid) return nyquist_mode;
  return 2 * index < m_grid ? index : index - m_grid;
}

inline double sinc(double x)
{
  return std::fabs(x) < 1e-8 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
}

// The largest kmax the grid resolves in every direction: the smallest Nyquist wavenumber pi M / L.
inline double nyquist_wavenumber(int m_grid, const std::array<double, 3> &length)
{
  const double longest = std::max(length[0], std::max(length[1], length[2]));
  return M_PI * m_grid / longest;
}

// Cloud-in-cell density on an M^3 grid of a periodic cell, plus what the exact self term needs.
class CicGrid {
 public:
  explicit CicGrid(int m_grid) : m(m_grid), density(static_cast<size_t>(m_grid) * m_grid * m_grid, 0.0) {}

  // s: reduced coordinates of the point in [0, 1) (x = lo + s L).
  void add_point(const std::array<double, 3> &s)
  {
    std::array<int, 3> lower;
    std::array<double, 3> t;
    for (int a = 0; a < 3; ++a) {
      double u = s[a] * m;
      u -= m * std::floor(u / m);    // periodic wrap, also for s slightly outside [0, 1)
      int cell = static_cast<int>(std::floor(u));
      if (cell >= m) cell = m - 1;
      lower[a] = cell;
      t[a] = u - cell;
    }
    for (int corner = 0; corner < 8; ++corner) {
      double weight = 1.0;
      std::array<int, 3> node;
      for (int a = 0; a < 3; ++a) {
        const int upper = (corner >> a) & 1;
        weight *= upper ? t[a] : 1.0 - t[a];
        node[a] = (lower[a] + upper) % m;
      }
      density[index(node)] += weight;
    }
    // Self term per direction: |(1-t) + t e^{-i theta}|^2 = [(1-t)^2 + t^2] + [2 t (1-t)] cos(theta).
    // The product over the 3 directions expands into 8 terms, one per subset of directions with
    // the cosine factor; their coefficients are summed over points.
    for (int subset = 0; subset < 8; ++subset) {
      double coefficient = 1.0;
      for (int a = 0; a < 3; ++a) {
        const double constant = (1.0 - t[a]) * (1.0 - t[a]) + t[a] * t[a];
        const double cosine = 2.0 * t[a] * (1.0 - t[a]);
        coefficient *= ((subset >> a) & 1) ? cosine : constant;
      }
      self_coefficients[subset] += coefficient;
    }
    points += 1.0;
  }

  size_t index(const std::array<int, 3> &node) const
  {
    return (static_cast<size_t>(node[0]) * m + node[1]) * m + node[2];
  }

  // Exact self term sum_j |w_j(k)|^2 at the mode of FFT indices (ix, iy, iz).
  double self_term(int ix, int iy, int iz) const
  {
    const std::array<double, 3> cosine = {std::cos(2.0 * M_PI * ix / m), std::cos(2.0 * M_PI * iy / m),
                                          std::cos(2.0 * M_PI * iz / m)};
    double sum = 0.0;
    for (int subset = 0; subset < 8; ++subset) {
      double factor = self_coefficients[subset];
      for (int a = 0; a < 3; ++a)
        if ((subset >> a) & 1) factor *= cosine[a];
      sum += factor;
    }
    return sum;
  }

  int m;
  std::vector<double> density;                 // M^3, row-major (x slowest)
  std::array<double, 8> self_coefficients{};   // additive over points (and over ranks)
  double points = 0.0;
};

// CIC window at a mode: W = prod_a sinc^2(pi m_a / M) (k_a H_a / 2 = pi m_a / M).
inline double cic_window(const std::array<int, 3> &mode, int m_grid)
{
  double w = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double s = sinc(M_PI * mode[a] / m_grid);
    w *= s * s;
  }
  return w;
}

// S(k) from a filled grid (summed over all ranks), binned. Requires kmax <= nyquist_wavenumber.
inline std::vector<std::array<double, 3>> gridded_structure_factor(const CicGrid &grid,
                                                                    const std::array<double, 3> &length,
                                                                    double kmax, int nbins)
{
  if (kmax > nyquist_wavenumber(grid.m, length) * (1.0 + 1e-12))
    throw std::invalid_argument("kmax beyond the Nyquist wavenumber of the grid");
  const int m = grid.m;
  const size_t total = grid.density.size();
  fftw_complex *data = fftw_alloc_complex(total);
  for (size_t q = 0; q < total; ++q) {
    data[q][0] = grid.density[q];
    data[q][1] = 0.0;
  }
  fftw_plan plan = fftw_plan_dft_3d(m, m, m, data, data, FFTW_FORWARD, FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);

  StructureFactorBins bins(kmax, nbins);
  const double n = grid.points;
  for (int ix = 0; ix < m; ++ix)
    for (int iy = 0; iy < m; ++iy)
      for (int iz = 0; iz < m; ++iz) {
        const std::array<int, 3> mode = {mode_number(ix, m), mode_number(iy, m), mode_number(iz, m)};
        if (mode[0] == nyquist_mode || mode[1] == nyquist_mode || mode[2] == nyquist_mode) continue;
        double k_sq = 0.0;
        for (int a = 0; a < 3; ++a) {
          const double k_a = 2.0 * M_PI * mode[a] / length[a];
          k_sq += k_a * k_a;
        }
        const double k = std::sqrt(k_sq);
        if (k <= 0.0 || k >= kmax) continue;
        const size_t q = grid.index({ix, iy, iz});
        const double power = data[q][0] * data[q][0] + data[q][1] * data[q][1];
        const double w = cic_window(mode, m);
        bins.add_mode(k, 1.0 + (power - grid.self_term(ix, iy, iz)) / (n * w * w));
      }
  fftw_free(data);
  return bins.rows();
}

// Reference: the direct sum over points for every mode with 0 < |k| < kmax. O(n * modes).
inline std::vector<std::array<double, 3>> direct_structure_factor(const std::vector<std::array<double, 3>> &positions,
                                                                   const std::array<double, 3> &length,
                                                                   double kmax, int nbins)
{
  StructureFactorBins bins(kmax, nbins);
  std::array<int, 3> highest;
  for (int a = 0; a < 3; ++a) highest[a] = static_cast<int>(std::floor(kmax * length[a] / (2.0 * M_PI)));
  const double n = static_cast<double>(positions.size());
  for (int mx = -highest[0]; mx <= highest[0]; ++mx)
    for (int my = -highest[1]; my <= highest[1]; ++my)
      for (int mz = -highest[2]; mz <= highest[2]; ++mz) {
        const std::array<double, 3> k = {2.0 * M_PI * mx / length[0], 2.0 * M_PI * my / length[1],
                                         2.0 * M_PI * mz / length[2]};
        const double magnitude = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
        if (magnitude <= 0.0 || magnitude >= kmax) continue;
        std::complex<double> sum = 0.0;
        for (const auto &x : positions)
          sum += std::polar(1.0, -(k[0] * x[0] + k[1] * x[1] + k[2] * x[2]));
        bins.add_mode(magnitude, std::norm(sum) / n);
      }
  return bins.rows();
}

}    // namespace isopack

#endif
