// RunWriters: the output files of a run (run_writers.hpp).
#include "run_writers.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "../io/state_table.hpp"
#include "hemo/io/json_section.hpp"

namespace hemo::detail {

namespace fs = std::filesystem;

RunWriters::RunWriters(const Simulation& sim, const std::string& directory, bool write_outputs,
                       bool with_diagnostics)
    : final_dir_(directory) {
  if (write_outputs) {
    dir_ = io::make_staging_directory(final_dir_);
    file_ = std::make_unique<io::FieldFile>((fs::path(dir_) / "fields.h5").string());
  }
  const auto openings = sim.openings();
  series_on_ = !openings.empty();
  if (series_on_) series_.header(openings);
  if (series_on_ && with_diagnostics) series_.add_diagnostics();
}

std::string RunWriters::fields_part() const { return file_ ? (fs::path(dir_) / "fields.h5.part").string() : ""; }

void RunWriters::snapshot(const Simulation& sim) {
  if (!file_) return;
  const FieldSnapshot f = sim.snapshot(true);
  // A non-finite snapshot is the divergence the guard reports at its next check: not written, so that the file
  // and its XDMF hold only fields a viewer can show (a diverged run ends with the last fields that passed).
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!finite(f.velocity) || !finite(f.pressure)) return;
  io::write_snapshot(*file_, "/snapshots/" + std::to_string(f.step), f, sim.grid());
  snapshot_steps_.push_back(f.step);
  snapshot_times_.push_back(f.time_s);
  snapshot_particles_.push_back(std::int64_t(f.sph.count));
  io::write_field_pictures(dir_, sim.scene().output.png_fields, f, sim.mask(), sim.grid(), std::to_string(f.step));
}

RunWriters::~RunWriters() { discard(); }

void RunWriters::discard() noexcept {
  file_.reset();  // an uncommitted io::FieldFile removes its ".part" file
  if (dir_.empty()) return;
  std::error_code ec;
  fs::remove_all(dir_, ec);
  dir_.clear();
}

void RunWriters::series_row(const Simulation& sim) {
  if (!series_on_) return;
  const FieldViews f = sim.fields();
  // The largest |u| from the largest |u|^2 (one square root per row, not per cell).
  const std::size_t cells = sim.grid().cells(), D = std::size_t(sim.grid().dimension);
  double u2max = 0;
  for (std::size_t n = 0; n < cells; ++n) {
    double u2 = 0;
    for (std::size_t a = 0; a < D; ++a) u2 += f.velocity[D * n + a] * f.velocity[D * n + a];
    u2max = std::max(u2max, u2);
  }
  series_.row(sim.time_s(), sim.openings(), std::sqrt(u2max), sim.last_diagnostics());
}

nlohmann::json resolved_case(const Simulation& sim) {
  const auto& d = sim.parameters();
  nlohmann::json resolved = sim.scene().resolved;
  resolved["derived"] = {{"nx", d.nx}, {"ny", d.ny}, {"dt_s", d.dt_s}, {"tau", d.tau},
                         {"nu_lattice", d.nu_lattice}, {"steps", d.steps}, {"reynolds", d.reynolds},
                         {"mach_estimate", d.mach_estimate}};
  if (d.dimension > 2) resolved["derived"]["nz"] = d.nz;
  return resolved;
}

void RunWriters::finish(const Simulation& sim, const std::string& status, const FieldSnapshot& last_good,
                        const nlohmann::json& summary, long keep_pictures_through, bool remove_checkpoint) {
  if (!file_) return;
  const GridRecord& g = sim.grid();
  const auto& d = sim.parameters();
  const auto& sc = sim.scene();
  const bool completed = status != "diverged";  // "stopped" (RunOptions::stop_after) writes as completed
  // The final fields; after a divergence, the last fields that passed the guard (with their wall data, unless a
  // restart diverged before its first check: the checkpoint holds their velocity, pressure and density only).
  const FieldSnapshot final_fields = completed ? sim.snapshot(true) : last_good;
  const bool with_wall = !final_fields.viscosity.empty();
  io::write_snapshot(*file_, "/fields", final_fields, g);
  const auto mask = sim.mask();
  file_->write("/geometry/mask", g.dataset_dims(1), mask.data());
  const auto sdf = sim.signed_distance();
  file_->write("/geometry/sdf", g.dataset_dims(1), sdf.data());
  if (with_wall) {
    std::vector<double> x(std::size_t(d.nx));
    for (int i = 0; i < d.nx; ++i) x[std::size_t(i)] = g.centre_m(i);
    file_->write("/wall/x_m", {std::size_t(d.nx)}, x.data());
    file_->write("/wall/bottom_wss_signed_Pa", {std::size_t(d.nx)}, final_fields.wall_bottom_Pa.data());
    file_->write("/wall/top_wss_signed_Pa", {std::size_t(d.nx)}, final_fields.wall_top_Pa.data());
  }
  const auto path = [this](const char* name) { return (fs::path(dir_) / name).string(); };
  if (series_on_) {
    io::write_text_atomic(path("timeseries.csv"), series_.text());
    if (!sc.output.png_fields.empty())
      io::write_timeseries_plot(path("timeseries.png"), series_.names(), series_.columns());
  }
  if (completed) io::write_field_pictures(dir_, sc.output.png_fields, final_fields, mask, g, "final");
  file_->attribute("/", "dx_m", d.dx_m);
  file_->attribute("/", "dt_s", d.dt_s);
  file_->attribute("/", "time_s", final_fields.time_s);
  file_->attribute("/", "status", status);
  file_->commit();
  file_.reset();
  if (sc.output.xdmf) {
    io::XdmfDescription x;
    x.nx = std::size_t(d.nx);
    x.ny = std::size_t(d.ny);
    x.nz = std::size_t(d.nz);
    x.dx_m = d.dx_m;
    for (std::size_t k = 0; k < snapshot_steps_.size(); ++k) {
      const std::string group = "/snapshots/" + std::to_string(snapshot_steps_[k]);
      x.steps.push_back({group, snapshot_times_[k]});
      if (snapshot_particles_[k] > 0)
        x.particle_steps.push_back({group + "/sph", std::size_t(snapshot_particles_[k]), snapshot_times_[k]});
    }
    // The final fields, or after a divergence the last that passed the guard, in time order among the snapshots
    // (without their wall data, the XDMF offers velocity, pressure and density for every step).
    const bool same_as_a_snapshot = std::any_of(x.steps.begin(), x.steps.end(), [&](const auto& step) {
      return step.time_s == final_fields.time_s;
    });
    if (completed || !same_as_a_snapshot) {
      const auto later = std::find_if(x.steps.begin(), x.steps.end(),
                                      [&](const auto& step) { return step.time_s > final_fields.time_s; });
      x.steps.insert(later, {"/fields", final_fields.time_s});
    }
    if (with_wall) x.scalar_fields = {"pressure", "density", "viscosity", "wss", "wss_signed"};
    if (with_wall && sim.has_sph()) {
      x.scalar_fields.push_back("sph_pressure");
      x.vector_fields.push_back("sph_velocity");
      if (final_fields.sph.count > 0)
        x.particle_steps.push_back({"/fields/sph", final_fields.sph.count, final_fields.time_s});
    }
    x.particle_vector_fields = {"velocity", "displacement"};
    io::write_xdmf(x, path("fields.xdmf"));
  }
  io::write_json_atomic(path("case.resolved.json"), summary["case"]);
  io::write_json_atomic(path("summary.json"), summary);
  io::publish_outputs(dir_, final_dir_, keep_pictures_through, remove_checkpoint);
  dir_.clear();
}

// The writers' part of a restart: the time-series rows so far and the snapshots written (their groups are copied
// back into the new fields.h5 from the checkpoint). The column count is checked before the rows are split.
void RunWriters::state(io::StateTable& t) {
  t.values<std::int64_t>(
      "series_columns", [this] { return std::vector<std::int64_t>{std::int64_t(series_.columns().size())}; },
      [](std::vector<std::int64_t>) {}, 1,
      [this](const std::vector<std::int64_t>& c, const io::CheckpointReader& r) {
        if (std::size_t(c[0]) != series_.columns().size())
          r.fail("/run/series has " + std::to_string(c[0]) + " columns, this run " +
                 std::to_string(series_.columns().size()));
      });
  t.values<double>(
      "series",
      [this] {
        std::vector<double> flat;
        for (const auto& c : series_.columns()) flat.insert(flat.end(), c.begin(), c.end());
        return flat;
      },
      [this](std::vector<double> flat) {
        auto& columns = series_.columns();
        const std::size_t n = columns.size(), rows = n > 0 ? flat.size() / n : 0;
        for (std::size_t c = 0; c < n; ++c)
          columns[c].assign(flat.begin() + std::ptrdiff_t(c * rows), flat.begin() + std::ptrdiff_t((c + 1) * rows));
      });
  t.vector("snapshot_steps", snapshot_steps_);
  t.vector("snapshot_times", snapshot_times_);
  t.vector("snapshot_particles", snapshot_particles_);
}

}  // namespace hemo::detail
