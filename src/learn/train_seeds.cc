// Several seeds of one training run (learn/train_seeds.h).
#include "biped/learn/train_seeds.h"

#include <algorithm>
#include <filesystem>

#include "biped/io/atomic_file.h"
#include "core/parallel.h"

namespace biped::learn {


std::vector<std::unique_ptr<Trainer>> trainSeeds(const TrainConfig& config, const BipedModel& model,
                                                 const std::vector<long>& seeds,
                                                 const MultiTrainOptions& options) {
  std::vector<std::unique_ptr<Trainer>> trainers(seeds.size());
  for (size_t i = 0; i < seeds.size(); ++i) {
    TrainConfig c = config;
    c.seed = seeds[i];
    trainers[i] = std::make_unique<Trainer>(c, model);
  }
  core::parallelFor(
      static_cast<long>(trainers.size()), std::max(1, options.threads), [] { return 0; },
      [&](long index, int&) {
        const size_t i = static_cast<size_t>(index);
        Trainer& t = *trainers[i];
        const std::string ck = options.checkpoint_path ? options.checkpoint_path(i) : std::string();
        // A checkpoint that exists is continued or refused, never silently replaced.
        std::error_code ec;
        if (options.resume && !ck.empty() && std::filesystem::exists(ck, ec))
          t.restore(io::readFile(ck), ck);
        const long every = t.config().checkpoint_every;
        const long chunk = std::max<long>(1, std::min(t.config().progress_every,
                                                      every > 0 ? every : t.config().progress_every));
        const long stop = options.stop_after > 0 ? options.stop_after : t.config().episodes;
        while (!t.done() && t.episode() < stop) {
          const long next_stop = std::min(stop, (t.episode() / chunk + 1) * chunk);
          t.run(next_stop);
          const bool stopping = t.episode() >= stop;
          if (!ck.empty() && ((every > 0 && (t.episode() % every == 0 || t.done())) ||
                              (stopping && options.stop_after > 0)))
            io::writeFileAtomic(ck, t.checkpoint());
          if (options.on_progress) options.on_progress(i, t.episode());
        }
      });
  return trainers;
}

double checkScore(const Trainer& t) {
  if (t.checks().empty()) return -1.0;
  return t.config().check.keep_best ? t.bestScore() : t.checks().back().score;
}

size_t bestTrainer(const std::vector<std::unique_ptr<Trainer>>& trainers) {
  size_t best = 0;
  for (size_t i = 1; i < trainers.size(); ++i)
    if (checkScore(*trainers[i]) > checkScore(*trainers[best])) best = i;
  return best;
}

}  // namespace biped::learn
