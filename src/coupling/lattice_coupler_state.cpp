// LatticeCoupler<L, Real>'s checkpoint table and the lumen update (lattice_coupler.hpp).
#include <cmath>
#include <stdexcept>

#include "../io/state_table.hpp"
#include "hemo/lbm/refill.hpp"
#include "lattice_coupler.hpp"

namespace hemo::detail {

// Everything the run's future depends on, bit for bit: the step counter, the current population array in the
// lattice's precision, what the last step imposed (open nodes' rho and u, the body force: the outputs read them
// before the next step sets them again), the per-cell rheology arrays, the openings, the initial mass and the step
// times so far, and the SPH module's state. Not stored, because the scene rebuilds them identically: the lumen
// and its links, the openings' layout, the sponge layers, the rheology table, the inlet waveforms, the SPH
// parameters and walls.
template <class L, class Real>
void LatticeCoupler<L, Real>::state(io::StateTable& root) {
  io::StateTable table = root.group("engine");
  auto& solver = lbm_.solver();
  auto& lat = solver.lattice();
  const std::size_t values = lat.cells() * std::size_t(L::Q);
  // The arrays swap every step: the populations go back into the array of the writer's parity (so that for a
  // fresh lattice even the other array's solid-cell entries, never read, match), hence the step first.
  table.values<std::int64_t>(
      "steps", [&solver] { return std::vector<std::int64_t>{solver.steps()}; },
      [&solver, &lat](std::vector<std::int64_t> s) {
        if (solver.steps() % 2 != s[0] % 2) lat.swap();
        solver.set_steps(long(s[0]));
      },
      1);
  table.values<Real>(
      "populations", [&lat, values] { return std::vector<Real>(lat.current(), lat.current() + values); },
      [&lat](std::vector<Real> g) { std::copy(g.begin(), g.end(), lat.current()); }, values);
  const std::size_t nodes = solver.open_nodes().size();
  table.values<Real>(
      "open_node_rho",
      [&solver] {
        std::vector<Real> v;
        for (const auto& node : solver.open_nodes()) v.push_back(node.rho);
        return v;
      },
      [&solver](std::vector<Real> v) {
        for (std::size_t k = 0; k < v.size(); ++k) solver.open_nodes()[k].rho = v[k];
      },
      nodes);
  table.values<Real>(
      "open_node_u",
      [&solver] {
        std::vector<Real> v;
        for (const auto& node : solver.open_nodes()) v.insert(v.end(), node.u.begin(), node.u.end());
        return v;
      },
      [&solver](std::vector<Real> v) {
        for (std::size_t k = 0; k < solver.open_nodes().size(); ++k)
          for (int a = 0; a < L::D; ++a) solver.open_nodes()[k].u[std::size_t(a)] = v[std::size_t(L::D) * k + std::size_t(a)];
      },
      std::size_t(L::D) * nodes);
  table.values<Real>(
      "force", [&solver] { return std::vector<Real>(solver.force().begin(), solver.force().end()); },
      [&solver](std::vector<Real> v) {
        lbm::Vec<L, Real> F{};
        std::copy(v.begin(), v.end(), F.begin());
        solver.set_force(F);
      },
      std::size_t(L::D));
  lbm_.state(table);
  io::StateTable openings = table.group("openings");
  openings_.state(openings);
  table.scalar("mass_initial", mass_initial_);
  // The lumen is rebuilt from the scene on restart, so a run whose walls moved (a lumen update, or compliant walls
  // that moved their links in place) cannot be restored from a checkpoint yet: refused, in one line, rather than
  // continued on the unmoved walls.
  const auto moves = [this] { return std::int64_t(lumen_updates_ + (walls_ ? walls_->record().link_moves : 0)); };
  table.values<std::int64_t>(
      "lumen_updates", [moves] { return std::vector<std::int64_t>{moves()}; }, [](std::vector<std::int64_t>) {},
      1, [moves](const std::vector<std::int64_t>& u, const io::CheckpointReader& r) {
        if (u[0] != 0 || moves() != 0)
          r.fail("the walls moved (update_lumen) in the run that wrote it or in this one: a moved lumen is not "
                 "restored from a checkpoint yet");
      });
  table.scalar("step_times/lbm_s", times_.lbm_s);
  table.scalar("step_times/sph_s", times_.sph_s);
  table.scalar("step_times/coupling_s", times_.coupling_s);
  table.custom("fields_changed", [](io::CheckpointWriter&) {}, [this](const io::CheckpointReader&) { changed(); });
  if (sph_) {
    io::StateTable sph = root.group("sph");
    sph_->state(sph);
  }
}

// The walls move: the lumen reclassifies the band and rebuilds its links and wall cells; the lattice takes the new
// solid flags and (Bouzidi walls) links with the wall velocity at their wall points x_f + q c_j dx; the cells that
// turned solid leave with their mass and those that turned fluid are refilled.
template <class L, class Real>
LumenChange LatticeCoupler<L, Real>::update_lumen(std::span<const std::size_t> band,
                                                  const std::function<double(const std::array<double, 3>&)>& d,
                                                  const LumenMotion& motion) {
  const bool bouzidi = scene_.lbm.walls == WallRule::Bouzidi;
  if (motion.wall_velocity_m_s && !bouzidi)
    throw std::invalid_argument("update_lumen: a wall velocity needs lbm.walls = \"bouzidi\" (halfway walls rest)");
  auto& solver = lbm_.solver();
  const auto& lat = solver.lattice();
  LumenChange change =
      lumen_.update(band, d, [faces = &lat](int axis, int side) {  // kept by the lumen for its wall cells
        return faces->face(axis, side).kind == lbm::FaceKind::Wall;
      });
  const double dx = params_.dx_m, to_lattice = params_.dt_s / dx;
  const geometry::Mask& mask = lumen_.geometry().mask;
  const auto centre = [&mask](std::size_t n) {
    const std::array<int, 3> p = mask.coordinates(n);
    return std::array<double, 3>{mask.cell_centre_x_m(p[0]), mask.cell_centre_y_m(p[1]),
                                 L::D == 3 ? mask.cell_centre_z_m(p[2]) : 0.0};
  };
  const auto lattice_velocity = [&](const std::array<double, 3>& x) {
    std::array<double, 3> u{0, 0, 0};
    if (motion.wall_velocity_m_s) {
      u = motion.wall_velocity_m_s(x);
      for (double& v : u) v *= to_lattice;
    }
    return u;
  };
  std::vector<lbm::WallLink> links = bouzidi ? lumen_.links() : std::vector<lbm::WallLink>{};
  if (motion.wall_velocity_m_s)
    for (lbm::WallLink& link : links) {
      std::array<double, 3> x = centre(std::size_t(link.cell));
      for (int a = 0; a < L::D; ++a) x[a] += link.q * L::c[link.dir][a] * dx;
      link.wall_velocity = lattice_velocity(x);
    }
  const double removed = lbm::cell_mass(solver, change.became_solid);
  solver.update_walls(change.became_fluid, change.became_solid, std::move(links));
  const auto& sdf = lumen_.geometry().sdf;
  const double added = lbm::refill(solver, change.became_fluid, motion.refill, [&](std::size_t n) {
    const std::array<double, 3> x = centre(n), u = lattice_velocity(x), nrm = sdf.normal(x[0], x[1], x[2]);
    lbm::WallPoint<L> w;
    for (int a = 0; a < L::D; ++a) w.velocity[a] = u[a], w.normal[a] = nrm[a];
    return w;
  });
  const double cell_kg = scene_.fluid.density_kg_m3 * std::pow(dx, L::D);
  change.removed_mass_kg = removed * cell_kg;
  change.added_mass_kg = added * cell_kg;
  ++lumen_updates_;
  changed();
  return change;
}

#define HEMO_COUPLER_STATE_MEMBERS(L, R)                              \
  template void LatticeCoupler<L, R>::state(io::StateTable&);         \
  template LumenChange LatticeCoupler<L, R>::update_lumen(            \
      std::span<const std::size_t>, const std::function<double(const std::array<double, 3>&)>&, \
      const LumenMotion&);
HEMO_COUPLER_STATE_MEMBERS(lbm::D2Q9, float)
HEMO_COUPLER_STATE_MEMBERS(lbm::D2Q9, double)
HEMO_COUPLER_STATE_MEMBERS(lbm::D3Q19, float)
HEMO_COUPLER_STATE_MEMBERS(lbm::D3Q19, double)
#undef HEMO_COUPLER_STATE_MEMBERS

}  // namespace hemo::detail
