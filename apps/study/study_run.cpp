// One study run: hemo::run without outputs, timed, its memory and key outputs recorded.
#include "study_run.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "hemo/coupling/simulation.hpp"

namespace hemo::study {

namespace {

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double load_average() {
  std::ifstream f("/proc/loadavg");
  double one = RunRecord::nan;
  if (f) f >> one;
  return one;
}

double number_at(const nlohmann::json& j, const char* a, const char* b) {
  if (!j.contains(a) || !j[a].is_object() || !j[a].contains(b) || !j[a][b].is_number()) return RunRecord::nan;
  return j[a][b].get<double>();
}

}  // namespace

double peak_resident_bytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream in(line.substr(6));
      double kB = 0;
      in >> kB;
      return kB * 1024.0;
    }
  }
  return 0.0;
}

std::vector<std::pair<std::string, double>> key_outputs(const nlohmann::json& s) {
  std::vector<std::pair<std::string, double>> out;
  auto add = [&](const std::string& key, double v) {
    if (std::isfinite(v)) out.emplace_back(key, v);
  };
  add("velocity.max_m_s", number_at(s, "velocity", "max_m_s"));
  add("wss.max_Pa", number_at(s, "wss", "max_Pa"));
  add("wss.mean_Pa", number_at(s, "wss", "mean_Pa"));
  add("forces.c_D", number_at(s, "forces", "c_D"));
  add("forces.c_L", number_at(s, "forces", "c_L"));
  add("geometry.stenosis_percent", number_at(s, "geometry", "stenosis_percent"));
  add("velocity.amplification", number_at(s, "velocity", "amplification"));
  add("pressure_drop_mmHg.max", number_at(s, "pressure_drop_mmHg", "max"));
  add("pressure_drop_mmHg.mean", number_at(s, "pressure_drop_mmHg", "mean"));
  if (s.contains("recirculation_length_m") && s["recirculation_length_m"].is_number())
    add("recirculation_length_m", s["recirculation_length_m"].get<double>());
  if (s.contains("windkessel") && s["windkessel"].is_array()) {
    int k = 0;
    for (const auto& w : s["windkessel"]) {
      const std::string tag = "windkessel." + w.value("face", std::string("outlet")) + std::to_string(k++) + ".";
      for (const char* name : {"pressure_mmHg", "pressure_min_mmHg", "pressure_max_mmHg"})
        if (w.contains(name) && w[name].is_number()) add(tag + name, w[name].get<double>());
    }
  }
  if (s.contains("validation") && s["validation"].is_object()) {
    for (const auto& [name, v] : s["validation"].items()) {
      if (!v.is_number() || name == "cells_across" || name == "cells_per_diameter") continue;
      if (name.find("analytic") != std::string::npos) continue;
      add("validation." + name, v.get<double>());
    }
  }
  return out;
}

RunRecord run_one(const Scene& scene, int threads) {
  RunRecord r;
  RunOptions opt;
  opt.quiet = true;
  opt.write_outputs = false;
  opt.threads = threads;
  const double cpu0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const RunResult res = hemo::run(scene, opt);
    const auto& s = res.summary;
    r.status = res.status;
    r.message = res.message;
    r.steps = s.value("steps", 0L);
    r.wall_time_s = s.value("wall_time_s", 0.0);
    r.mlups = s.value("mlups", 0.0);
    const auto& L = s["lattice"];
    r.nx = L.value("nx", 0);
    r.ny = L.value("ny", 0);
    r.cells = long(r.nx) * long(r.ny);
    r.fluid_cells = L.value("fluid_cells", 0L);
    r.dx_m = L.value("dx_m", 0.0);
    r.dt_s = L.value("dt_s", 0.0);
    r.tau = L.value("tau", 0.0);
    r.mach_estimate = L.value("mach_estimate", 0.0);
    r.collision = L.value("collision", std::string());
    r.walls = L.value("walls", std::string());
    r.precision = L.value("precision", std::string());
    r.bytes_per_cell = L.value("bytes_per_cell", 0.0);
    r.model_bytes = r.bytes_per_cell * double(r.cells);
    if (s.contains("steady")) {
      r.steady_reached = s["steady"].value("reached", false);
      r.steady_last_change = s["steady"].value("last_relative_change", RunRecord::nan);
    }
    if (res.status == "completed") {
      r.outputs = key_outputs(s);
      if (s.contains("validation")) r.validation = s["validation"];
    }
  } catch (const std::exception& e) {
    r.status = "failed";
    r.message = e.what();
  }
  r.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_time_s = cpu_seconds() - cpu0;
  r.vmhwm_bytes = peak_resident_bytes();
  r.load_average = load_average();
  return r;
}

}  // namespace hemo::study
