// hemo-solve CASE.json: reads and checks a case, runs it, writes summary.json, fields.h5 and case.resolved.json
// (with --checkpoint-every N also checkpoint.h5; --restart FILE continues a run from one). --case-keys prints the
// case-format table (every key, its default and meaning; coupling/case_keys.hpp) as the README shows it.
// Exit codes: 0 completed, 2 bad input (one line naming the key or file), 3 diverged, 130 / 143 interrupted by
// SIGINT / SIGTERM (after a checkpoint), 1 any other failure.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "hemo/coupling/case_keys.hpp"
#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"
#include "hemo/io/json_section.hpp"
#include "hemo/version.hpp"

namespace {

// SIGINT / SIGTERM: the run ends after the step in progress with a checkpoint (RunOptions::interrupt); a second
// signal ends the process at once.
std::atomic<int> interrupt_signal{0};
extern "C" void on_interrupt(int signal) {
  if (interrupt_signal.exchange(signal) != 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

// 10^12 steps: 46 days at 250 000 steps per second, far beyond any case; a larger count is a typo.
constexpr long max_steps = 1000000000000;

void print_progress(const hemo::StepProgress& p, bool tty) {
  const double frac = double(p.step) / double(p.total);
  const double eta = frac > 0 ? p.wall_s * (1 - frac) / frac : 0;
  if (tty) {
    const int width = 30, filled = int(frac * width);
    std::fprintf(stderr, "\r[%-*s] %3.0f%%  step %ld/%ld  t = %.4g s  %.1f MLUPS  ETA %.0f s ", width,
                 std::string(std::size_t(filled), '#').c_str(), 100 * frac, p.step, p.total, p.time_s, p.mlups, eta);
    if (p.step == p.total) std::fprintf(stderr, "\n");
  } else {
    static int last_decile = -1;
    const int decile = int(frac * 10 + 1e-9);
    if (decile != last_decile) {
      last_decile = decile;
      std::fprintf(stderr, "hemo: %3d%%  step %ld/%ld  t = %.4g s  %.1f MLUPS  ETA %.0f s\n", decile * 10, p.step,
                   p.total, p.time_s, p.mlups, eta);
    }
  }
}

// A count given on the command line: digits only, 1 to `most` (CLI11's own range check prints the double limit).
long count_option(const std::string& option, const std::string& text, long most) {
  const bool digits = !text.empty() && text.size() <= 19 && text.find_first_not_of("0123456789") == std::string::npos;
  const long value = digits ? std::stol(text) : 0;
  if (value < 1 || value > most)
    throw CLI::ValidationError(option, "must be a whole number from 1 to " + std::to_string(most) + " (got \"" +
                                           hemo::io::shown(text) + "\")");
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  CLI::App app{"hemo-solve: lattice Boltzmann blood-flow solver. Runs CASE.json and writes its outputs."};
  std::string case_file;
  hemo::RunOptions opt;
  std::string threads, steps, checkpoint_every;
  app.add_option("case", case_file, "case file (JSON, SI units)")->required();
  app.add_option("--out", opt.output_directory, "output directory (default: the case's output.directory)");
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)");
  app.add_option("--steps", steps, "run this many steps instead of the case's run length");
  app.add_flag("--quiet", opt.quiet, "no parameter lines and no progress");
  app.add_flag("--force", opt.force, "overwrite an output directory that already holds results");
  app.add_option("--checkpoint-every", checkpoint_every,
                 "write OUT/checkpoint.h5 every N steps (atomically; only the latest is kept)");
  app.add_option("--restart", opt.restart,
                 "continue the run from this checkpoint (of the same case); outputs go to its directory unless "
                 "--out is given, and replace the results there without --force");
  app.set_version_flag("--version", std::string("hemo-solve ") + hemo::version + " (" + hemo::git_commit + ")");
  app.add_flag_callback(
      "--case-keys",
      [] {
        std::cout << hemo::keys::case_keys_markdown();
        throw CLI::Success();
      },
      "print the case-format table (Markdown: key, default, meaning) and exit");
  // Every command-line error is bad input: one line naming the option, exit 2 (CLI11's own codes are 100-120).
  try {
    app.parse(argc, argv);
    if (!threads.empty()) opt.threads = int(count_option("--threads", threads, 4096));
    if (!steps.empty()) opt.steps = count_option("--steps", steps, max_steps);
    if (!checkpoint_every.empty()) opt.checkpoint_every = count_option("--checkpoint-every", checkpoint_every, max_steps);
  } catch (const CLI::Success& e) {  // --help, --version, --case-keys
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    if (what.size() > 240) what = what.substr(0, 228) + "...";
    std::cerr << "hemo-solve: error: " << hemo::io::one_line(what) << " (hemo-solve --help lists the options)\n";
    return 2;
  }
  const bool tty = isatty(fileno(stderr));
  opt.interrupt = &interrupt_signal;
  if (!opt.quiet) opt.progress = [tty](const hemo::StepProgress& p) { print_progress(p, tty); };

  hemo::Scene scene;
  try {
    scene = hemo::io::read_case_file(case_file);
    // Before any work: a checkpoint of another case, or a directory that cannot be written, is reported now.
    if (!opt.restart.empty()) hemo::checkpoint_step(opt.restart, scene);
    const hemo::OutputTarget target = hemo::output_target(scene, opt);
    hemo::io::check_output_directory(target.directory, target.overwrite);
  } catch (const hemo::io::CaseError& e) {
    std::cerr << "hemo-solve: error: " << e.what() << "\n";
    return 2;
  }
  try {
    const hemo::RunResult r = hemo::run(scene, opt);
    if (r.exit_code != 0) {  // diverged (3) or interrupted (128 + the signal)
      std::cerr << "hemo-solve: " << r.message << "\n";
      return r.exit_code;
    }
    if (!opt.quiet) {
      const auto& s = r.summary;
      std::cerr << "hemo: completed " << s["steps"] << " steps in " << s["wall_time_s"].get<double>() << " s ("
                << s["mlups"].get<double>() << " MLUPS); max velocity " << s["velocity"]["max_m_s"].get<double>()
                << " m/s";
      if (s.contains("validation")) {
        std::cerr << "; validation " << s["validation"]["reference"].get<std::string>() << ":";
        for (const auto& [key, value] : s["validation"].items())
          if (value.is_number_float()) std::cerr << " " << key << " " << value.get<double>();
      }
      std::cerr << "\n";
    }
    return 0;
  } catch (const hemo::io::CaseError& e) {
    std::cerr << "hemo-solve: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "hemo-solve: error: " << case_file << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hemo-solve: error: " << e.what() << "\n";
    return 1;
  }
}
