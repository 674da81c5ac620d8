// biped sweep: a grid of training configs × seeds, trained and evaluated, merged into
// one results table. Local (all cells on the cores), one cell (--index, for a job
// array or GNU parallel), or merge finished cells (--collect).
#include <chrono>
#include <cstdio>

#include "cli/command.h"
#include "cli/progress.h"
#include "biped/io/atomic_file.h"
#include "biped/core/error.h"
#include "biped/sweep/sweep_runner.h"

namespace biped::cli {
namespace {

struct Args {
  std::string spec;
  std::string out;
  long index = -1;
  int threads = 0;
  bool count = false;
  std::string collect;
};

// sweep::collect, the cells not done named with this command's --index.
std::string collect(const std::string& dir) {
  const std::string missing = sweep::missingCells(dir);
  if (!missing.empty()) throw InputError(dir + ": cells not done yet: " + missing + " (run them with --index)");
  return sweep::collect(dir);
}

void run(const Args& a) {
  if (!a.collect.empty()) {
    std::printf("%s", collect(a.collect).c_str());
    std::printf("\nwrote %sresults.csv and %sresults.md\n", io::joinPath(a.collect, "").c_str(),
                io::joinPath(a.collect, "").c_str());
    return;
  }
  if (a.spec.empty()) throw InputError("sweep: give a SWEEP.yaml (or --collect DIR)");
  const sweep::SweepSpec spec = sweep::SweepSpec::load(a.spec);
  if (a.count) {
    std::printf("%zu\n", spec.cellCount());
    return;
  }
  if (a.out.empty()) throw InputError("sweep: --out DIR is required");
  const auto t0 = std::chrono::steady_clock::now();
  if (a.index >= 0) {
    sweep::writeSpec(spec, a.out);
    const io::Json r = sweep::runCell(spec, static_cast<size_t>(a.index));
    io::writeFileAtomic(sweep::cellPath(a.out, static_cast<size_t>(a.index)), r.dump());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("cell %ld of %zu (%s, seed %ld) done in %.1f s: %s\n", a.index, spec.cellCount(),
                r["config"].string().c_str(), static_cast<long>(r["seed"].number()), s,
                sweep::cellPath(a.out, static_cast<size_t>(a.index)).c_str());
    return;
  }
  const int threads = a.threads > 0 ? a.threads : spec.threads;
  // A progress bar on a terminal; otherwise one line per finished cell (its success at
  // the first evaluation mass), for logs.
  ProgressBar bar("sweep", 0);
  const size_t ran = sweep::runAll(spec, a.out, threads, [&](size_t done, size_t todo, size_t index, const io::Json& r) {
    if (bar.active()) {
      bar.update(static_cast<long>(done), static_cast<long>(todo));
      return;
    }
    std::printf("cell %zu/%zu done: %s seed %ld, success %.3f\n", index + 1, spec.cellCount(),
                r["config"].string().c_str(), static_cast<long>(r["seed"].number()),
                r["evaluations"][0]["success_rate"].number());
    std::fflush(stdout);
  });
  bar.finish();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n%s", collect(a.out).c_str());
  std::printf("\n%zu cells run (%zu already done) in %.1f s on %d threads; wrote %sresults.csv and "
              "%sresults.md\n",
              ran, spec.cellCount() - ran, s, threads, io::joinPath(a.out, "").c_str(), io::joinPath(a.out, "").c_str());
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand(
      "sweep", "Train and evaluate a grid of training configs x seeds; one results table");
  cmd->add_option("spec", args->spec, "Sweep file (e.g. models/sweeps/paper_alpha_gamma.yaml)");
  cmd->add_option("--out", args->out, "Output directory (cells/, sweep.yaml, results.csv, results.md)");
  cmd->add_option("--index", args->index,
                  "Run only cell I (0-based; e.g. $SLURM_ARRAY_TASK_ID), then merge with --collect")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", args->threads, "Cells run at once locally (default: the file's threads)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--count", args->count, "Print the number of cells and exit (for job-array sizes)");
  cmd->add_option("--collect", args->collect, "Merge the finished cells in DIR into its results table");
  cmd->callback([args] { run(*args); });
}

}  // namespace

BIPED_COMMAND("sweep", setup);

}  // namespace biped::cli
