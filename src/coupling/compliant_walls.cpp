// CompliantWalls (compliant_walls.hpp): the particles on the rest wall, the displaced wall's distance and
// velocity for the lumen update, and the record the summary reports.
#include "compliant_walls.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "hemo/geometry/lumen_update.hpp"
#include "hemo/io/json_section.hpp"
#include "hemo/lbm/descriptors.hpp"

namespace hemo::detail {

namespace {

constexpr double radius_cells = 1.5;  // R of the Shepard means, in dx
// The in-place link move: the particles may drift by max_drift_cells dx from their place at the last lumen update,
// and the nodes within active_reach_cells dx of the wall are refreshed every step (>= sqrt(2) + max_drift_cells).
constexpr double max_drift_cells = 0.5, active_reach_cells = 2.0;

std::string mm(double x_m) { return io::show_number(std::round(x_m * 1e6) / 1e3 + 0.0); }  // + 0: no "-0"

// The resolved parameters of the block (the rules of its keys, case_keys.hpp).
CompliantWallRecord resolve(const Scene& sc, const DerivedParameters& d, double inlet_width_m,
                            double lattice_reference_Pa) {
  const Scene::CompliantWall& w = *sc.compliant_wall;
  const std::string where = sc.case_file + ": /compliant_wall/";
  CompliantWallRecord r;
  r.reference_width_m = w.reference_width_m.value_or(inlet_width_m);
  if (!(r.reference_width_m > 0))
    throw io::CaseError(where + "reference_width_m: the case has no inlet opening to take it from; give it");
  r.stiffness_Pa_m = w.stiffness_Pa_m.value_or(2 / (w.distensibility_1_Pa * r.reference_width_m));
  r.distensibility_1_Pa = 2 / (r.stiffness_Pa_m * r.reference_width_m);
  r.areal_mass_kg_m2 = w.areal_mass_kg_m2.value_or(sc.fluid.density_kg_m3 * r.reference_width_m / 10);
  r.unloaded_pressure_Pa = w.unloaded_pressure_Pa.value_or(lattice_reference_Pa);
  r.band_m = w.band_m.value_or(r.reference_width_m / 8 + 2 * std::sqrt(2.0) * d.dx_m);
  r.clamped_end_m = w.clamped_end_m.value_or(r.reference_width_m / 2);
  r.update_interval_steps = w.update_interval_steps;
  const double narrow = std::min(d.nx, d.ny) * d.dx_m;
  if (2 * r.band_m >= narrow)
    throw io::CaseError(where + "band_m: the band (2 x " + io::show_number(r.band_m) + " m) is wider than the domain (" +
                        io::show_number(narrow) + " m)");
  if (r.band_m < 2 * std::sqrt(2.0) * d.dx_m)
    throw io::CaseError(where + "band_m: must be at least 2 sqrt(2) dx = " +
                        io::show_number(2 * std::sqrt(2.0) * d.dx_m) + " m (the links of the moved wall)");
  return r;
}

sph::PressureLoadedWall<2>::Parameters wall_parameters(const Scene::CompliantWall& w, const CompliantWallRecord& r) {
  sph::PressureLoadedWall<2>::Parameters p;
  p.law = w.wall_law;
  p.stiffness_Pa_m = r.stiffness_Pa_m;
  p.stiffening_length_m = w.stiffening_length_m;
  p.areal_mass_kg_m2 = r.areal_mass_kg_m2;
  p.damping_ratio = w.damping_ratio;
  p.unloaded_pressure_Pa = r.unloaded_pressure_Pa;
  p.held = w.hold_fixed;
  return p;
}

}  // namespace

CompliantWalls::CompliantWalls(const Scene& sc, const DerivedParameters& d, const geometry::Geometry& rest,
                               double inlet_width_m, double lattice_reference_Pa, const std::array<bool, 4>& open_face,
                               double throat_x_m)
    : dx_(d.dx_m),
      nx_(d.nx),
      ny_(d.ny),
      record_(resolve(sc, d, inlet_width_m, lattice_reference_Pa)),
      wall_(wall_parameters(*sc.compliant_wall, record_)),
      refill_(sc.compliant_wall->refill),
      plaque_(sc.compliant_wall->plaque),
      case_file_(sc.case_file) {
  if (plaque_) {
    record_.plaque_stiffness_factor = plaque_->stiffness_factor;
    record_.plaque_transition_m = plaque_->transition_m.value_or(record_.reference_width_m / 4);
  }
  place_particles(rest, open_face);
  build_buckets();
  band_ = geometry::band_around(rest.mask, rest.sdf, record_.band_m);
  weigh_band_nodes(rest.sdf);
  node_d_.assign(node_d0_.size(), 0);
  node_u_.assign(2 * node_d0_.size(), 0);
  refresh(true);
  choose_active();
  record_.bytes = bytes();
  // Stations: the throat, and the last free section upstream of a right-hand opening.
  const double L = nx_ * dx_, c = record_.clamped_end_m;
  record_.throat_x_m = throat_x_m;
  record_.outlet_x_m = open_face[1] && L - 2 * c - dx_ > L / 2 ? L - 2 * c - dx_ : std::nan("");
  for (std::size_t k = 0; k < wall_.size(); ++k) {
    if (wall_.clamp(k) <= 0) continue;
    if (std::abs(wall_.rest(k)[0] - record_.throat_x_m) <= dx_) throat_.push_back(k);
    if (std::abs(wall_.rest(k)[0] - record_.outlet_x_m) <= dx_) outlet_.push_back(k);
  }
}

// One particle at the foot of every wall cell of the rest lumen, with its clamp and its distance to the medial axis.
void CompliantWalls::place_particles(const geometry::Geometry& rest, const std::array<bool, 4>& open_face) {
  const geometry::Mask& mask = rest.mask;
  const double L = nx_ * dx_, H = ny_ * dx_, c = record_.clamped_end_m;
  const auto solid = [&](int i, int j) { return i >= 0 && j >= 0 && i < nx_ && j < ny_ && !mask.cells[mask.index(i, j)]; };
  long fluid = 0;
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      if (!mask.cells[mask.index(i, j)]) continue;
      ++fluid;
      bool wall = false;
      for (int b = -1; b <= 1 && !wall; ++b)
        for (int a = -1; a <= 1 && !wall; ++a) wall = solid(i + a, j + b);
      if (!wall) continue;
      const double x = (i + 0.5) * dx_, y = (j + 0.5) * dx_;
      const double d0 = rest.sdf.distance(x, y);
      const auto n0 = rest.sdf.normal(x, y);
      if (n0[0] == 0 && n0[1] == 0) continue;  // on a medial axis: no wall direction
      const std::array<double, 2> f{x - d0 * n0[0], y - d0 * n0[1]};
      double s = std::numeric_limits<double>::infinity();
      if (open_face[0]) s = std::min(s, f[0]);
      if (open_face[1]) s = std::min(s, L - f[0]);
      if (open_face[2]) s = std::min(s, f[1]);
      if (open_face[3]) s = std::min(s, H - f[1]);
      const double phi = c > 0 ? std::clamp(s / c - 1, 0.0, 1.0) : 1.0;
      wall_.add(f, {-n0[0], -n0[1]}, phi, plaque_factor(f, n0));
      // h_k: the largest d0 along the inward normal before it falls again (the medial axis).
      double h = 0;
      for (double t = 0; t < L + H; t += 0.5 * dx_) {
        const double px = f[0] + t * n0[0], py = f[1] + t * n0[1];
        if (px < 0 || py < 0 || px > L || py > H) break;
        const double dp = rest.sdf.distance(px, py);
        if (dp < h - 0.5 * dx_) break;
        h = std::max(h, dp);
      }
      medial_.push_back(h);
    }
  record_.particles = wall_.size();
  if (const auto& pl = plaque_; pl && record_.plaque_particles == 0)
    throw io::CaseError(case_file_ + ": /compliant_wall/plaque: no wall point lies within x = " +
                        io::show_number(pl->x_min_m) + " .. " + io::show_number(pl->x_max_m) + " m on its side");
  record_.area_rest_m2 = record_.area_m2 = record_.area_min_m2 = record_.area_max_m2 = double(fluid) * dx_ * dx_;
}

// The stiffness factor s of a wall point f whose inward normal is n0: 1, or within the plaque's extent and side
// 1 / s = 1 + (1 / s_p - 1) r, r = min(1, (x - x_min) / t, (x_max - x) / t) (t the transition; t = 0: r = 1).
double CompliantWalls::plaque_factor(const std::array<double, 2>& f, const std::array<double, 2>& n0) {
  if (!plaque_ || f[0] < plaque_->x_min_m || f[0] > plaque_->x_max_m) return 1.0;
  const bool bottom = n0[1] > 0;  // the fluid lies above it
  if ((plaque_->side == PlaqueSide::Bottom && !bottom) || (plaque_->side == PlaqueSide::Top && bottom)) return 1.0;
  const double t = record_.plaque_transition_m, inside = std::min(f[0] - plaque_->x_min_m, plaque_->x_max_m - f[0]);
  const double r = t > 0 ? std::min(1.0, inside / t) : 1.0;
  if (!(r > 0)) return 1.0;
  ++record_.plaque_particles;
  return r < 1 ? 1 / (1 + (1 / plaque_->stiffness_factor - 1) * r) : plaque_->stiffness_factor;
}

// Buckets of the particles by the cell of their rest point (CSR over the cells).
void CompliantWalls::build_buckets() {
  const std::size_t cells = std::size_t(nx_) * std::size_t(ny_);
  std::vector<std::uint32_t> cell_of(wall_.size());
  bucket_start_.assign(cells + 1, 0);
  for (std::size_t k = 0; k < wall_.size(); ++k) {
    const auto& p = wall_.rest(k);
    const int i = std::clamp(int(std::floor(p[0] / dx_)), 0, nx_ - 1), j = std::clamp(int(std::floor(p[1] / dx_)), 0, ny_ - 1);
    cell_of[k] = std::uint32_t(std::size_t(j) * std::size_t(nx_) + std::size_t(i));
    ++bucket_start_[cell_of[k] + 1];
  }
  for (std::size_t n = 0; n < cells; ++n) bucket_start_[n + 1] += bucket_start_[n];
  bucket_.resize(wall_.size());
  std::vector<std::uint32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
  for (std::size_t k = 0; k < wall_.size(); ++k) bucket_[fill[cell_of[k]]++] = std::uint32_t(k);
}

void CompliantWalls::bind_sph_wall(const std::vector<std::array<double, 2>>& feet, const SphWallLaw& law) {
  record_.load = "sph_fluid";
  record_.distensibility_1_Pa = law.distensibility_1_Pa;
  record_.stiffness_Pa_m = 2 / (law.distensibility_1_Pa * record_.reference_width_m);
  record_.areal_mass_kg_m2 = law.areal_mass_kg_m2;
  record_.unloaded_pressure_Pa = law.unloaded_pressure_Pa;
  const double R = radius_cells * law.spacing_m;
  // The feet by cell of side R, so that each particle looks at the 3 x 3 cells around its rest point.
  const int cx = int(std::ceil(nx_ * dx_ / R)) + 1, cy = int(std::ceil(ny_ * dx_ / R)) + 1;
  const auto cell = [&](double x, double y) {
    return std::pair{std::clamp(int(std::floor(x / R)), 0, cx - 1), std::clamp(int(std::floor(y / R)), 0, cy - 1)};
  };
  std::vector<std::vector<std::uint32_t>> cells(std::size_t(cx) * std::size_t(cy));
  for (std::size_t f = 0; f < feet.size(); ++f) {
    const auto [a, b] = cell(feet[f][0], feet[f][1]);
    cells[std::size_t(b) * std::size_t(cx) + std::size_t(a)].push_back(std::uint32_t(f));
  }
  sph_entry_start_.assign(1, 0);
  for (std::size_t k = 0; k < wall_.size(); ++k) {
    const auto& p = wall_.rest(k);
    const auto [a0, b0] = cell(p[0], p[1]);
    const std::size_t first = sph_entry_k_.size();
    double total = 0;
    for (int b = std::max(b0 - 1, 0); b <= std::min(b0 + 1, cy - 1); ++b)
      for (int a = std::max(a0 - 1, 0); a <= std::min(a0 + 1, cx - 1); ++a)
        for (std::uint32_t f : cells[std::size_t(b) * std::size_t(cx) + std::size_t(a)]) {
          const double r = std::hypot(feet[f][0] - p[0], feet[f][1] - p[1]);
          if (!(r < R)) continue;
          sph_entry_k_.push_back(f);
          sph_entry_w_.push_back((1 - r / R) * (1 - r / R));
          total += sph_entry_w_.back();
        }
    for (std::size_t e = first; e < sph_entry_w_.size(); ++e) sph_entry_w_[e] /= total;
    sph_entry_start_.push_back(std::uint32_t(sph_entry_k_.size()));
  }
  sph_xi_.assign(feet.size(), 0);
  sph_v_.assign(feet.size(), 0);
  record_.bytes = bytes();
}

std::string compliant_wall_context(const CompliantWallRecord& w) {
  std::string s = " The compliant walls had moved by " + mm(w.xi_min_m) + " to " + mm(w.xi_max_m) + " mm";
  if (std::isfinite(w.throat_x_m))
    s += " (at the throat " + mm(w.throat_xi_min_m) + " to " + mm(w.throat_xi_max_m) + " mm)";
  return s + " and the lumen area by " + io::show_number(std::round(1e3 * (w.area_m2 / w.area_rest_m2 - 1)) / 10) +
         "%: a wall moved inward speeds the flow (compliant_wall.distensibility_1_Pa, unloaded_pressure_Pa).";
}

std::int32_t CompliantWalls::slot_of(int i, int j) const {
  if (i < -1 || j < -1 || i > nx_ || j > ny_) return -1;
  return node_slot_[std::size_t(j + 1) * std::size_t(nx_ + 2) + std::size_t(i + 1)];
}

void CompliantWalls::refresh(bool all) {
  const std::ptrdiff_t slots = std::ptrdiff_t(all ? node_d0_.size() : active_slots_.size());
  // A node is a few weighted particle reads (~10 ns); a parallel region costs a few microseconds here.
#pragma omp parallel for schedule(static) if (slots > 1024)
  for (std::ptrdiff_t a = 0; a < slots; ++a) refresh_slot(all ? std::size_t(a) : active_slots_[std::size_t(a)]);
}

void CompliantWalls::refresh_slot(std::size_t s) {
  double xi = 0, ux = 0, uy = 0;
  for (std::uint32_t e = entry_start_[s]; e < entry_start_[s + 1]; ++e) {
    const std::size_t k = entry_k_[e];
    const double w = entry_w_[e], v = w * wall_.velocity(k);
    xi += w * wall_.displacement(k);
    ux += v * wall_.normal(k)[0];
    uy += v * wall_.normal(k)[1];
  }
  node_d_[s] = node_d0_[s] + xi;
  node_u_[2 * s] = ux, node_u_[2 * s + 1] = uy;
}

double CompliantWalls::distance(const std::array<double, 3>& x) const {
  const std::int32_t slot = slot_of(int(std::floor(x[0] / dx_)), int(std::floor(x[1] / dx_)));
  if (slot < 0) throw std::logic_error("CompliantWalls::distance: a point outside the band");
  return node_d_[std::size_t(slot)];
}

CompliantWalls::Update CompliantWalls::classify(const std::vector<std::uint8_t>& fluid) {
  const double most = max_drift_cells * dx_;
  if (!watched_ready_) {  // the first call after a band update: only the cells within reach of the drift stay
    for (WatchedCell& w : watched_)
      if ((w.d_ref > 0) != (fluid[w.cell] != 0)) w.d_ref = 0;
    std::erase_if(watched_, [most](const WatchedCell& w) { return std::abs(w.d_ref) > most; });
    watched_ready_ = true;
  }
  double drift = 0;
  for (std::size_t k = 0; k < wall_.size(); ++k) drift = std::max(drift, std::abs(wall_.displacement(k) - xi_ref_[k]));
  if (!(drift <= most)) return Update::Band;
  const double bound = drift * (1 + 1e-9) + 1e-12 * dx_;  // round-off in the means
  flipped_.clear();
  for (const WatchedCell& w : watched_)
    if (std::abs(w.d_ref) <= bound && (node_d_[w.slot] > 0) != (fluid[w.cell] != 0)) flipped_.push_back(w.cell);
  return flipped_.empty() ? Update::Move : Update::Cells;
}

// The nodes within active_reach_cells dx of the wall (by their last values): every node a link reads while the
// particles drift by at most max_drift_cells dx (a link's nodes lie within sqrt(2) dx of the wall), and every cell
// that can change class before an update (within the drift of the wall).
void CompliantWalls::choose_active() {
  const double reach = active_reach_cells * dx_;
  active_slots_.clear();
  slot_active_.assign(node_d_.size(), 0);
  for (std::size_t s = 0; s < node_d_.size(); ++s)
    if (std::abs(node_d_[s]) <= reach) active_slots_.push_back(std::uint32_t(s)), slot_active_[s] = 1;
  watched_.clear();
  for (std::size_t n : band_) {
    const std::int32_t slot = slot_of(int(n % std::size_t(nx_)), int(n / std::size_t(nx_)));
    if (slot_active_[std::size_t(slot)]) watched_.push_back({n, std::size_t(slot), node_d_[std::size_t(slot)]});
  }
  watched_ready_ = false;
  xi_ref_.resize(wall_.size());
  for (std::size_t k = 0; k < wall_.size(); ++k) xi_ref_[k] = wall_.displacement(k);
  link_nodes_.clear();
  links_indexed_ = false;
}

void CompliantWalls::index_links(const std::vector<lbm::WallLink>& links) {
  if (links_indexed_) return;
  link_nodes_.resize(links.size(), LinkNodes{-1, 0, 0, 0, -1, -1, -1, -1, false});
  for (std::size_t k = 0; k < links.size(); ++k) {
    LinkNodes& m = link_nodes_[k];
    const lbm::WallLink& l = links[k];
    if (m.cell == l.cell && m.dir == l.dir) continue;
    const auto& c = lbm::D2Q9::c[std::size_t(l.dir)];
    const int i = int(l.cell % nx_), j = int(l.cell / nx_);
    m = {l.cell, l.dir, i, j, slot_of(i, j), slot_of(i + c[0], j + c[1]), slot_of(i + c[0], j), slot_of(i, j + c[1]),
         false};
    // The nodes the link reads (its ends, and the cells its wall point can lie in) join the nodes refreshed every
    // step: d is a distance only to first order, so they may lie beyond the active reach.
    const std::int32_t nodes[4] = {m.f, m.s, m.across, m.along};
    m.reachable = nodes[0] >= 0 && nodes[1] >= 0;
    for (const std::int32_t n : nodes)
      if (n >= 0 && !slot_active_[std::size_t(n)]) activate(std::size_t(n));
  }
  links_indexed_ = true;
}

// Node s joins the active nodes, refreshed now from the particles.
void CompliantWalls::activate(std::size_t s) {
  slot_active_[s] = 1;
  active_slots_.push_back(std::uint32_t(s));
  refresh_slot(s);
}

bool CompliantWalls::move_link(std::size_t k, lbm::WallLink& link, const std::array<int, 2>& c,
                               double to_lattice) const {
  const LinkNodes& m = link_nodes_[k];
  if (!m.reachable) return false;
  const double d_f = node_d_[std::size_t(m.f)], d_s = node_d_[std::size_t(m.s)];
  link.q = d_f > 0 && d_s <= 0 ? d_f / (d_f - d_s) : 0.5;  // as geometry/wall_links.hpp from node values
  // The wall point x_f + q c dx with the arithmetic of a lumen update (LatticeCoupler::update_lumen), so that both
  // read the same node; beyond the band the wall rests (velocity()).
  // Its cell is one of the four index_links made active (q <= 1 along c): no slot table or activity look-up.
  const double x = (m.i + 0.5) * dx_ + link.q * c[0] * dx_, y = (m.j + 0.5) * dx_ + link.q * c[1] * dx_;
  const bool moved_x = int(std::floor(x / dx_)) != m.i, moved_y = int(std::floor(y / dx_)) != m.j;
  const std::int32_t u = moved_x ? (moved_y ? m.s : m.across) : (moved_y ? m.along : m.f);
  if (u < 0) {
    link.wall_velocity = {0.0, 0.0, 0.0};
    return true;
  }
  link.wall_velocity = {node_u_[2 * std::size_t(u)] * to_lattice, node_u_[2 * std::size_t(u) + 1] * to_lattice, 0.0};
  return true;
}

// d0 and the normalised Shepard weights of the foot at every node of a band cell (the cell's own and, on the
// domain's edge, the ghost nodes beside it), so that distance() at a node is one short sum.
void CompliantWalls::weigh_band_nodes(const geometry::SignedDistanceField& rest) {
  const int row = nx_ + 2;
  node_slot_.assign(std::size_t(row) * std::size_t(ny_ + 2), -1);
  std::vector<std::uint8_t> in_band(std::size_t(nx_) * std::size_t(ny_), 0);
  for (std::size_t n : band_) in_band[n] = 1;
  const double R = radius_cells * dx_;
  entry_start_.assign(1, 0);
  for (int j = -1; j <= ny_; ++j)
    for (int i = -1; i <= nx_; ++i) {
      const int ci = std::clamp(i, 0, nx_ - 1), cj = std::clamp(j, 0, ny_ - 1);
      if (!in_band[std::size_t(cj) * std::size_t(nx_) + std::size_t(ci)]) continue;
      const double x = (i + 0.5) * dx_, y = (j + 0.5) * dx_;
      const double d0 = rest.distance(x, y);
      const auto n0 = rest.normal(x, y);
      const std::array<double, 2> f{x - d0 * n0[0], y - d0 * n0[1]};
      const std::size_t first = entry_k_.size();
      double total = 0;
      for (int b = std::max(int(std::floor(f[1] / dx_)) - 2, 0); b <= std::min(int(std::floor(f[1] / dx_)) + 2, ny_ - 1); ++b)
        for (int a = std::max(int(std::floor(f[0] / dx_)) - 2, 0); a <= std::min(int(std::floor(f[0] / dx_)) + 2, nx_ - 1); ++a) {
          const std::size_t n = std::size_t(b) * std::size_t(nx_) + std::size_t(a);
          for (std::uint32_t q = bucket_start_[n]; q < bucket_start_[n + 1]; ++q) {
            const auto& p = wall_.rest(bucket_[q]);
            const double r = std::hypot(p[0] - f[0], p[1] - f[1]);
            if (!(r < R)) continue;
            entry_k_.push_back(bucket_[q]);
            entry_w_.push_back((1 - r / R) * (1 - r / R));
            total += entry_w_.back();
          }
        }
      for (std::size_t e = first; e < entry_w_.size(); ++e) entry_w_[e] /= total;
      node_slot_[std::size_t(j + 1) * std::size_t(row) + std::size_t(i + 1)] = std::int32_t(node_d0_.size());
      node_d0_.push_back(d0);
      entry_start_.push_back(std::uint32_t(entry_k_.size()));
    }
}

std::array<double, 3> CompliantWalls::velocity(const std::array<double, 3>& x) const {
  const std::int32_t slot = slot_of(int(std::floor(x[0] / dx_)), int(std::floor(x[1] / dx_)));
  if (slot < 0) return {0.0, 0.0, 0.0};  // beyond the band the wall rests
  return {node_u_[2 * std::size_t(slot)], node_u_[2 * std::size_t(slot) + 1], 0.0};
}

void CompliantWalls::observe() {
  const double limit = record_.band_m - 2 * std::sqrt(2.0) * dx_;
  for (std::size_t k = 0; k < wall_.size(); ++k) {
    const double xi = wall_.displacement(k);
    record_.xi_min_m = std::min(record_.xi_min_m, xi);
    record_.xi_max_m = std::max(record_.xi_max_m, xi);
    if (std::isfinite(xi) && std::abs(xi) <= limit && -xi <= 0.9 * medial_[k]) continue;
    record_.failure = failure_at(k, limit);
    return;
  }
  const auto extremes = [&](const std::vector<std::size_t>& station, double& lo, double& hi) {
    for (std::size_t k : station) lo = std::min(lo, wall_.displacement(k)), hi = std::max(hi, wall_.displacement(k));
  };
  extremes(throat_, record_.throat_xi_min_m, record_.throat_xi_max_m);
  extremes(outlet_, record_.outlet_xi_min_m, record_.outlet_xi_max_m);
}

std::string CompliantWalls::failure_at(std::size_t k, double limit) const {
  const double xi = wall_.displacement(k);
  const auto& p = wall_.rest(k);
  std::string at = "(";
  at += mm(p[0]);
  at += ", ";
  at += mm(p[1]);
  at += ") mm";
  const std::string load = " (transmural pressure " + io::show_number(std::round(wall_.load(k))) + " Pa)";
  if (!std::isfinite(xi)) return "compliant_wall: the wall displacement at " + at + " is not finite";
  if (std::abs(xi) > limit)
    return "compliant_wall: the wall at " + at + " moved by " + mm(xi) + " mm, beyond the band's +-" + mm(limit) +
           " mm (compliant_wall.band_m)" + load;
  return "compliant_wall: the walls close the lumen at " + at + ": moved inward by " + mm(-xi) + " mm of the " +
         mm(medial_[k]) + " mm to the lumen's axis" + load;
}

void CompliantWalls::updated(const LumenChange& change, bool band) {
  links_indexed_ = false;  // the links changed: index them again (index_links)
  if (band) {
    choose_active();
    ++record_.band_updates;
  }
  ++record_.updates;
  record_.cells_became_fluid += long(change.became_fluid.size());
  record_.cells_became_solid += long(change.became_solid.size());
  record_.added_mass_kg += change.added_mass_kg;
  record_.removed_mass_kg += change.removed_mass_kg;
  record_.area_m2 += (double(change.became_fluid.size()) - double(change.became_solid.size())) * dx_ * dx_;
  record_.area_min_m2 = std::min(record_.area_min_m2, record_.area_m2);
  record_.area_max_m2 = std::max(record_.area_max_m2, record_.area_m2);
  sample_area();
}

void CompliantWalls::sample_area() {
  // The area against the mean load of the free particles: dA/dp by least squares. The means of the healthy wall
  // and of the plaque apart.
  double load = 0, xi = 0, n = 0, plaque_load = 0, plaque_xi = 0, plaque_n = 0;
  for (std::size_t k = 0; k < wall_.size(); ++k) {
    if (wall_.clamp(k) < 1) continue;
    if (wall_.stiffness_factor(k) != 1.0) {  // the plaque at its full stiffness, not its transitions
      if (wall_.stiffness_factor(k) == record_.plaque_stiffness_factor)
        plaque_load += wall_.load(k), plaque_xi += wall_.displacement(k), plaque_n += 1;
      continue;
    }
    load += wall_.load(k), xi += wall_.displacement(k), n += 1;
  }
  if (plaque_n > 0) record_.plaque_xi_mean_m = plaque_xi / plaque_n, record_.plaque_load_mean_Pa = plaque_load / plaque_n;
  if (n == 0) return;
  const double p = load / n, a = record_.area_m2;
  record_.free_xi_mean_m = xi / n;
  record_.free_load_mean_Pa = p;
  fit_n_ += 1, fit_p_ += p, fit_a_ += a, fit_pp_ += p * p, fit_pa_ += p * a, fit_aa_ += a * a;
  const double spp = fit_pp_ - fit_p_ * fit_p_ / fit_n_, spa = fit_pa_ - fit_p_ * fit_a_ / fit_n_;
  const double saa = fit_aa_ - fit_a_ * fit_a_ / fit_n_;
  record_.fit_samples = long(fit_n_);
  if (spp > 0) record_.area_per_pressure_m2_Pa = spa / spp;
  if (spp > 0 && saa > 0) record_.area_fit_r2 = spa * spa / (spp * saa);
}

std::size_t CompliantWalls::bytes() const {
  return bucket_start_.size() * sizeof(std::uint32_t) +
         band_.size() * sizeof(std::size_t) + wall_.size() * (11 * sizeof(double) + sizeof(std::uint32_t)) +
         node_slot_.size() * sizeof(std::int32_t) + node_d0_.size() * (sizeof(double) + sizeof(std::uint32_t)) +
         entry_k_.size() * (sizeof(std::uint32_t) + sizeof(double)) +
         active_slots_.size() * sizeof(std::uint32_t) + slot_active_.size() + watched_.size() * sizeof(WatchedCell) +
         xi_ref_.size() * sizeof(double) + link_nodes_.capacity() * sizeof(LinkNodes) +
         node_d_.size() * 3 * sizeof(double) + sph_entry_start_.size() * sizeof(std::uint32_t) +
         sph_entry_k_.size() * (sizeof(std::uint32_t) + sizeof(double)) + 2 * sph_xi_.size() * sizeof(double);
}

}  // namespace hemo::detail
