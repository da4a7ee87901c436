#pragma once
// RunWriters (internal to run()): every output file of a run, each written atomically (a ".part" file renamed
// when complete; io/output_files.hpp).
//   fields.h5       snapshots /snapshots/<step> at the output interval, the final fields /fields (after a
//                   divergence: the last fields that passed the guard), the geometry (/geometry/mask, sdf), the
//                   wall profiles of the signed WSS (/wall), and the run's attributes
//   fields.xdmf     the ParaView description of fields.h5 (io/xdmf.hpp)
//   timeseries.csv  a row every time-series interval (io/run_files.hpp), with its plot when pictures are asked
//   png/            the case's pictures at each snapshot and at the end
//   case.resolved.json and summary.json last, so that a summary saying "completed" means every file is there.
// The files are written into a staging directory beside the earlier run's (io::make_staging_directory) and
// published into the output directory by finish() once all are written; a run that cannot finish them (a full
// disk, any failure) removes the staging directory (discard(), or the destructor), leaving the earlier results
// as they were.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../io/run_files.hpp"
#include "hemo/coupling/simulation.hpp"
#include "hemo/io/output_files.hpp"
#include "hemo/io/xdmf.hpp"

namespace hemo::io {
class StateTable;
}

namespace hemo::detail {

class RunWriters {
 public:
  // Makes the staging directory and opens fields.h5 there (as fields.h5.part) when outputs are written; the time
  // series' columns from the openings, with the stenosis diagnostics' when the run samples them.
  RunWriters(const Simulation& sim, const std::string& directory, bool write_outputs, bool with_diagnostics);
  ~RunWriters();
  RunWriters(const RunWriters&) = delete;
  RunWriters& operator=(const RunWriters&) = delete;

  // fields.h5 while it is being written (io::FieldFile writes <path>.part), "" without outputs.
  std::string fields_part() const;
  bool has_series() const { return series_on_; }

  void snapshot(const Simulation& sim);
  void series_row(const Simulation& sim);
  // The final fields, the geometry, the time series, the pictures, fields.xdmf, case.resolved.json and
  // summary.json; then publishes them (io::publish_outputs with these two rules).
  void finish(const Simulation& sim, const std::string& status, const FieldSnapshot& last_good,
              const nlohmann::json& summary, long keep_pictures_through, bool remove_checkpoint);

  void state(io::StateTable& table);

  // Removes the staging directory with every file this run has written; the checkpoint (written by run() into
  // the output directory itself) and the earlier run's results stay.
  void discard() noexcept;

 private:
  std::string final_dir_, dir_;  // the output directory; the staging directory the files are written into
  std::unique_ptr<io::FieldFile> file_;
  io::TimeSeries series_;
  bool series_on_ = false;
  std::vector<long> snapshot_steps_;
  std::vector<double> snapshot_times_;
  std::vector<std::int64_t> snapshot_particles_;  // particles in each snapshot's /sph group (0: none)
};

// case.resolved.json: the case as read with every default filled in, and the derived lattice parameters.
nlohmann::json resolved_case(const Simulation& sim);

}  // namespace hemo::detail
