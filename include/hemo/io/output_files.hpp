#pragma once
// Output files, each written atomically: the content goes to "<name>.part" and is renamed onto <name> only when
// complete, so a reader never sees a half-written file.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hemo::io {

// What a failed write says: "<path>: write failed: no space left on the device (12 kB free at the time)" when
// the device is full (errno ENOSPC or EDQUOT, or under 64 kB free on its file system), else the system's reason
// for `error`.
std::string write_failure(const std::string& path, int error);

// Writes text (or bytes) to path through path + ".part" and a rename; a failed write removes the ".part" file and
// throws write_failure().
void write_text_atomic(const std::string& path, const std::string& text);
void write_json_atomic(const std::string& path, const nlohmann::json& j);

// An HDF5 file of fields: created as "<path>.part", renamed to <path> by commit(). Datasets are addressed by
// absolute paths ("/fields/velocity"); missing groups are created.
class FieldFile {
 public:
  explicit FieldFile(std::string path);
  ~FieldFile();  // closes; a file that was not committed is removed (HDF5's handle is closed at most once)
  FieldFile(const FieldFile&) = delete;
  FieldFile& operator=(const FieldFile&) = delete;

  void write(const std::string& dataset, const std::vector<std::size_t>& dims, const double* data);
  void write(const std::string& dataset, const std::vector<std::size_t>& dims, const std::uint8_t* data);
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  bool exists(const std::string& object) const;
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A run writes its outputs into a staging directory beside the earlier run's files, <dir>/.hemo-partial-<pid>
// (created here; those of processes that have ended are removed), and publishes them only once all are written,
// so that the earlier results stay whole until then, and stay untouched when the run fails.
std::string make_staging_directory(const std::string& dir);

// Publishes a staging directory's files into `dir`, replacing an earlier run's: first what it left under the
// names a run writes (summary.json first, so that the directory stops claiming results; then
// case.resolved.json, fields.h5, fields.xdmf, timeseries.csv and .png, png/<field>_<step>.png for steps after
// `keep_pictures_through` (a restart keeps the pictures of the steps before its checkpoint),
// png/<field>_final.png, their ".part" files, and checkpoint.h5 when `remove_checkpoint`); then each new file
// is renamed in, summary.json last; then the staging directory is removed. Other files are left alone.
void publish_outputs(const std::string& staging, const std::string& dir, long keep_pictures_through,
                     bool remove_checkpoint);

// The first step of publish_outputs (also for tests).
void remove_previous_outputs(const std::string& dir, long keep_pictures_through, bool remove_checkpoint);

// Reads a dataset back (tests, restarts): the values and the dimensions.
std::vector<double> read_dataset(const std::string& file, const std::string& dataset, std::vector<std::size_t>* dims);

}  // namespace hemo::io
