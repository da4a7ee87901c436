#pragma once
// Staging a relaxation policy's per-cell records through a block of doubles, for the kernel's vectorised runs.
//
// GCC sizes a vectorised loop by the narrowest type it loads or stores: with 64-byte vectors a loop that stores a
// one-byte clamp flag or a float viscosity steps 64 (or 16) cells per iteration, with a 32-cell epilogue, and every
// cell of a shorter remainder runs scalar. A vessel's rows are runs of tens of cells, so most of the Carreau-Yasuda
// carotid ran scalar (docs/performance.md). A policy with narrow records therefore also offers a view of itself
// whose records are doubles, indexed from a block's first cell:
//   static constexpr int stage_slots;                                  // doubles per cell it stages
//   View stage_view(double* stage, std::size_t stride, std::ptrdiff_t begin, std::ptrdiff_t end) const;
//       // slot s of cell n is stage[s * stride + n - begin]; loads the inputs it stages (the sponge's dtau)
//   void publish(const double* stage, std::size_t stride, std::ptrdiff_t begin, std::ptrdiff_t end) const;
//       // stores the staged outputs into the policy's own arrays (float tau; the clamp flag, derived there from
//       // the staged tau: a bool converted to a number in the loop would not vectorise)
// and the kernel runs a vectorised run in blocks of at most stage_cells cells: view, the loop, publish. The staged
// values are the same conversions of the same numbers, so the results are bit for bit those of direct stores.
#include <algorithm>
#include <cstddef>

#include "hemo/lbm/descriptors.hpp"

namespace hemo::lbm {

inline constexpr std::ptrdiff_t stage_cells = 256;

template <class Relax>
concept Staged = requires { Relax::stage_slots; };

template <class Relax>
inline constexpr int stage_slots_of = [] {
  if constexpr (Staged<Relax>) return int(Relax::stage_slots);
  else return 0;
}();

// The policy's staged view, or the policy itself when it has nothing to stage.
template <class Relax>
HEMO_INLINE auto stage_view_of(const Relax& r, double* stage, std::size_t stride, std::ptrdiff_t begin,
                               std::ptrdiff_t end) {
  if constexpr (Staged<Relax>) return r.stage_view(stage, stride, begin, end);
  else return r;
}

template <class Relax>
HEMO_INLINE void publish_of(const Relax& r, const double* stage, std::size_t stride, std::ptrdiff_t begin,
                            std::ptrdiff_t end) {
  if constexpr (Staged<Relax>) r.publish(stage, stride, begin, end);
}

// body(policy, b, e) over [begin, end): in blocks through a stage when the policy has narrow records, else at once.
template <class Relax, class Body>
HEMO_INLINE void over_stage_blocks(const Relax& r, std::ptrdiff_t begin, std::ptrdiff_t end, Body&& body) {
  if constexpr (Staged<Relax>) {
    alignas(64) double stage[std::size_t(Relax::stage_slots) * std::size_t(stage_cells)];
    for (std::ptrdiff_t b = begin; b < end; b += stage_cells) {
      const std::ptrdiff_t e = std::min(b + stage_cells, end);
      auto view = r.stage_view(stage, std::size_t(stage_cells), b, e);
      body(view, b, e);
      r.publish(stage, std::size_t(stage_cells), b, e);
    }
  } else {
    Relax own = r;
    body(own, begin, end);
  }
}

}  // namespace hemo::lbm
