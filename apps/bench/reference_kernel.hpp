#pragma once
// The yardsticks hemo-bench times the solver's kernel against, on the same periodic D2Q9 lattice:
//
// ReferenceKernel: a plain two-array pull kernel, written the way a textbook writes it (Krueger et al. 2017,
//   ch. 3.5 and 10.7): f_i(x, t+1) = f_i*(x - c_i, t), rho = sum f_i, u = sum c_i f_i / rho,
//   f_i^eq = w_i rho (1 + 3 c_i.u + 9/2 (c_i.u)^2 - 3/2 u^2), then BGK  f_i* = f_i - (f_i - f_i^eq) / tau, or TRT
//   with omega+ = 1/tau and omega- from the magic parameter Lambda = (tau+ - 1/2)(tau- - 1/2) = 3/16.
//   Structure of arrays f[i * N + n], no boundaries, no lists, no shifted populations.
// CopyKernel: the same pull and store with no arithmetic (each population scaled by a run-time 1): the traffic of a
//   two-array kernel (9 loads, 9 stores, 9 write-allocates per cell) at the speed memory gives it, the bound.
#include <cstddef>
#include <vector>

namespace hemo::bench {

template <class Real>
class ReferenceKernel {
 public:
  ReferenceKernel(int nx, int ny, double tau, bool trt) : nx_(nx), ny_(ny), trt_(trt) {
    const std::size_t N = std::size_t(nx) * ny;
    a_.assign(9 * N, Real(0));
    b_.assign(9 * N, Real(0));
    omega_ = Real(1 / tau);
    omega_minus_ = trt ? Real(1 / (0.5 + (3.0 / 16.0) / (tau - 0.5))) : omega_;
  }

  // Equilibrium of rho, u in every population of cell n (the initial state).
  void set(std::size_t n, Real rho, Real ux, Real uy) {
    Real f[9];
    equilibrium(rho, ux, uy, f);
    for (int i = 0; i < 9; ++i) a_[i * cells() + n] = f[i];
  }
  std::size_t cells() const { return std::size_t(nx_) * ny_; }
  const Real* populations() const { return a_.data(); }

  void step() { trt_ ? step_with<true>() : step_with<false>(); }

 private:
  template <bool Trt>
  void step_with() {
    const std::ptrdiff_t N = std::ptrdiff_t(cells());
    const Real* src = a_.data();
    Real* dst = b_.data();
    const Real wp = omega_, wm = omega_minus_;
#pragma omp parallel for schedule(static)
    for (int y = 0; y < ny_; ++y) {
      const std::ptrdiff_t ym = (y + ny_ - 1) % ny_, yp = (y + 1) % ny_;
      const std::ptrdiff_t r = std::ptrdiff_t(y) * nx_, rm = ym * nx_, rp = yp * nx_;
      // interior columns: the sources sit at constant offsets (vectorised); the two edge columns wrap.
#pragma omp simd
      for (std::ptrdiff_t x = 1; x < nx_ - 1; ++x) cell<Trt>(src, dst, N, wp, wm, r + x, r, rm, rp, x - 1, x, x + 1);
      cell<Trt>(src, dst, N, wp, wm, r, r, rm, rp, nx_ - 1, 0, 1);
      if (nx_ > 1) cell<Trt>(src, dst, N, wp, wm, r + nx_ - 1, r, rm, rp, nx_ - 2, nx_ - 1, 0);
    }
    a_.swap(b_);
  }

  static inline __attribute__((always_inline)) void equilibrium(Real rho, Real ux, Real uy, Real (&f)[9]) {
    const Real usq = Real(1.5) * (ux * ux + uy * uy);
    const Real cu[9] = {0, ux, uy, -ux, -uy, ux + uy, uy - ux, -ux - uy, ux - uy};
    const Real w[9] = {Real(4) / 9, Real(1) / 9, Real(1) / 9, Real(1) / 9, Real(1) / 9,
                       Real(1) / 36, Real(1) / 36, Real(1) / 36, Real(1) / 36};
    for (int i = 0; i < 9; ++i) f[i] = w[i] * rho * (1 + 3 * cu[i] + Real(4.5) * cu[i] * cu[i] - usq);
  }

  // Cell n = r + xc of row r; rows rm (y - 1) and rp (y + 1); columns xm (x - 1), xc, xp (x + 1).
  // Velocities: 0 rest, 1 (1,0), 2 (0,1), 3 (-1,0), 4 (0,-1), 5 (1,1), 6 (-1,1), 7 (-1,-1), 8 (1,-1).
  template <bool Trt>
  static inline __attribute__((always_inline)) void cell(const Real* src, Real* dst, std::ptrdiff_t N, Real wp,
                                                         Real wm, std::ptrdiff_t n, std::ptrdiff_t r,
                                                         std::ptrdiff_t rm, std::ptrdiff_t rp, std::ptrdiff_t xm,
                                                         std::ptrdiff_t xc, std::ptrdiff_t xp) {
    Real f[9];
    f[0] = src[n];
    f[1] = src[1 * N + r + xm];
    f[2] = src[2 * N + rm + xc];
    f[3] = src[3 * N + r + xp];
    f[4] = src[4 * N + rp + xc];
    f[5] = src[5 * N + rm + xm];
    f[6] = src[6 * N + rm + xp];
    f[7] = src[7 * N + rp + xp];
    f[8] = src[8 * N + rp + xm];
    Real rho = 0;
    for (int i = 0; i < 9; ++i) rho += f[i];
    const Real ux = (f[1] - f[3] + f[5] - f[6] - f[7] + f[8]) / rho;
    const Real uy = (f[2] - f[4] + f[5] + f[6] - f[7] - f[8]) / rho;
    Real feq[9];
    equilibrium(rho, ux, uy, feq);
    if constexpr (!Trt) {
      for (int i = 0; i < 9; ++i) dst[i * N + n] = f[i] - wp * (f[i] - feq[i]);
      return;
    }
    constexpr int opp[9] = {0, 3, 4, 1, 2, 7, 8, 5, 6};
    for (int i = 0; i < 9; ++i) {
      const int o = opp[i];
      const Real plus = Real(0.5) * ((f[i] + f[o]) - (feq[i] + feq[o]));
      const Real minus = Real(0.5) * ((f[i] - f[o]) - (feq[i] - feq[o]));
      dst[i * N + n] = f[i] - wp * plus - wm * minus;
    }
  }

  int nx_, ny_;
  bool trt_;
  Real omega_, omega_minus_;
  std::vector<Real> a_, b_;
};

template <class Real>
class CopyKernel {
 public:
  CopyKernel(int nx, int ny, Real scale) : nx_(nx), ny_(ny), scale_(scale) {
    a_.assign(9 * std::size_t(nx) * ny, Real(1));
    b_.assign(a_.size(), Real(0));
  }
  void step() {
    const std::ptrdiff_t N = std::ptrdiff_t(nx_) * ny_;
    const std::ptrdiff_t off[9] = {0, 1, nx_, -1, -nx_, nx_ + 1, nx_ - 1, -nx_ - 1, -nx_ + 1};
    const Real* src = a_.data();
    Real* dst = b_.data();
    const Real s = scale_;
#pragma omp parallel for schedule(static)
    for (int y = 1; y < ny_ - 1; ++y) {  // the pull of the interior rows; the wrap changes no traffic
#pragma omp simd
      for (std::ptrdiff_t n = std::ptrdiff_t(y) * nx_ + 1; n < std::ptrdiff_t(y + 1) * nx_ - 1; ++n)
        for (int i = 0; i < 9; ++i) dst[i * N + n] = s * src[i * N + n - off[i]];
    }
    a_.swap(b_);
  }

 private:
  int nx_, ny_;
  Real scale_;
  std::vector<Real> a_, b_;
};

}  // namespace hemo::bench
