// The output-directory check hemo-solve runs right after reading a case (see include/hemo/io/case_reader.hpp), and
// the staging and publication of a run's outputs (include/hemo/io/output_files.hpp).
// run() creates the directory only after the geometry and the engine are built; a directory that cannot be made
// would otherwise be reported after that work, and a half-made tree could be left behind.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <signal.h>
#include <unistd.h>

#include "hemo/io/case_reader.hpp"
#include "hemo/io/output_files.hpp"

namespace hemo::io {

namespace fs = std::filesystem;

namespace {

void probe_write(const fs::path& dir, const std::string& label) {
  const fs::path probe = dir / ".hemo-write-test";
  FILE* f = std::fopen(probe.c_str(), "w");
  if (!f) throw CaseError(one_line(label + ": output directory is not writable (" + std::strerror(errno) + ")"));
  std::fclose(f);
  std::error_code ec;
  fs::remove(probe, ec);
}

// Removes the directories this check made, deepest first; fs::remove refuses a non-empty one, so nothing that
// something else put there meanwhile is lost.
void remove_created(std::vector<fs::path>& created) {
  std::error_code ec;
  for (auto it = created.rbegin(); it != created.rend(); ++it) fs::remove(*it, ec);
  created.clear();
}

}  // namespace

void check_output_directory(const std::string& dir, bool force) {
  if (dir.empty()) throw CaseError("output directory: the path is empty (set /output/directory or --out)");
  fs::path target = fs::path(dir).lexically_normal();
  if (target.filename().empty() && target.has_parent_path()) target = target.parent_path();  // "out/x/" -> "out/x"
  std::error_code ec;
  const auto status = fs::status(target, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw CaseError(one_line(dir + ": output path exists and is not a directory"));
    if (fs::exists(target / "summary.json", ec) && !force)
      throw CaseError(one_line(dir + ": output directory already holds results (use --force to overwrite)"));
    probe_write(target, dir);
    return;
  }

  // The missing levels, deepest first, down to the nearest ancestor that exists.
  std::vector<fs::path> missing;
  fs::path base = target;
  while (!base.empty() && !fs::exists(fs::symlink_status(base, ec))) {
    missing.push_back(base);
    base = base.parent_path();
  }
  if (base.empty()) base = ".";
  if (!fs::is_directory(base, ec))
    throw CaseError(one_line(dir + ": cannot create the output directory: '" + base.string() + "' is not a directory"));

  std::vector<fs::path> created;
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    const bool made = fs::create_directory(*it, ec);
    if (ec) {
      remove_created(created);
      const std::string parent = it->has_parent_path() ? it->parent_path().string() : ".";
      throw CaseError(one_line(dir + ": cannot create the output directory in '" + parent + "' (" + ec.message() + ")"));
    }
    if (made) created.push_back(*it);
  }
  try {
    probe_write(target, dir);
  } catch (...) {
    remove_created(created);
    throw;
  }
  remove_created(created);
}

void prepare_output_directory(const std::string& dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw CaseError(dir + ": output path exists and is not a directory");
    if (fs::exists(fs::path(dir) / "summary.json") && !overwrite)
      throw CaseError(dir + ": output directory already holds results (use --force to overwrite)");
  }
  fs::create_directories(dir, ec);
  if (ec) throw CaseError(dir + ": cannot create the output directory (" + ec.message() + ")");
  const auto probe = fs::path(dir) / ".hemo-write-test";
  {
    FILE* f = std::fopen(probe.c_str(), "w");
    if (!f) throw CaseError(dir + ": output directory is not writable");
    std::fclose(f);
  }
  fs::remove(probe, ec);
}

namespace {

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The step of a picture this solver names png/<field>_<step>.png, -1 for <field>_final.png, nullopt for any other
// file (which is left alone).
std::optional<long> picture_step(const std::string& file) {
  constexpr std::array<std::string_view, 4> fields{"velocity_", "pressure_", "wss_", "viscosity_"};
  std::string_view name(file);
  if (name.size() > 5 && name.substr(name.size() - 5) == ".part") name.remove_suffix(5);
  if (name.size() < 5 || name.substr(name.size() - 4) != ".png") return std::nullopt;
  name.remove_suffix(4);
  for (const std::string_view field : fields) {
    if (name.substr(0, field.size()) != field) continue;
    const std::string_view tag = name.substr(field.size());
    if (tag == "final") return -1L;
    if (tag.size() > 18 || !all_digits(tag)) return std::nullopt;
    return std::stol(std::string(tag));
  }
  return std::nullopt;
}

}  // namespace

void remove_previous_outputs(const std::string& dir, long keep_pictures_through, bool remove_checkpoint) {
  std::error_code ec;
  std::vector<std::string> names{"summary.json", "case.resolved.json", "fields.h5", "fields.xdmf", "timeseries.csv",
                                 "timeseries.png"};
  if (remove_checkpoint) names.push_back("checkpoint.h5");
  for (const auto& name : names) {
    fs::remove(fs::path(dir) / name, ec);
    fs::remove(fs::path(dir) / (name + ".part"), ec);
  }
  const fs::path png = fs::path(dir) / "png";
  if (!fs::is_directory(png, ec)) return;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(png, ec)) {
    const auto step = picture_step(entry.path().filename().string());
    if (step && (*step < 0 || *step > keep_pictures_through)) stale.push_back(entry.path());
  }
  for (const auto& file : stale) fs::remove(file, ec);
}

std::string make_staging_directory(const std::string& dir) {
  constexpr std::string_view prefix = ".hemo-partial-";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.size() > 9 || !all_digits(pid)) continue;
    if (::kill(pid_t(std::stol(pid)), 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), ec);  // its run ended
  }
  const fs::path staging = fs::path(dir) / (std::string(prefix) + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec) throw std::runtime_error(staging.string() + ": cannot create the staging directory (" + ec.message() + ")");
  return staging.string();
}

void publish_outputs(const std::string& staging, const std::string& dir, long keep_pictures_through,
                     bool remove_checkpoint) {
  remove_previous_outputs(dir, keep_pictures_through, remove_checkpoint);
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(staging))
    if (entry.is_regular_file() && entry.path().filename() != "summary.json") files.push_back(entry.path());
  const auto move_in = [&](const fs::path& from) {
    const fs::path to = fs::path(dir) / fs::relative(from, staging);
    fs::create_directories(to.parent_path());
    fs::rename(from, to);
  };
  for (const auto& file : files) move_in(file);
  if (fs::exists(fs::path(staging) / "summary.json")) move_in(fs::path(staging) / "summary.json");
  fs::remove_all(staging);
}

}  // namespace hemo::io
