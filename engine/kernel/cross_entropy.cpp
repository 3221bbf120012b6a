#include "kernel/cross_entropy.h"

#include <algorithm>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "core/parallel.h"
#include "core/pmf.h"
#include "core/rng.h"
#include "kernel/reference.h"
#include "kernel/simulate.h"
#include "model/proposal.h"
#include "model/vehicle_draw.h"

namespace platoon {

namespace {

//! Share of the new frequencies in each round's g (the rest is the previous g).
constexpr double kSmoothing = 0.7;
//! Share of the uniform pmf over the support mixed into g after each round: the elite of a round
//! can be a handful of platoons, and without it g would collapse onto their values and the
//! levels would stall.
constexpr double kUniformShare = 0.05;

}  // namespace

CrossEntropyResult tune_cross_entropy(const Scenario& s, double D0_mps2, std::uint64_t seed,
                                      int threads, const std::atomic<bool>* cancel) {
  const SamplingSpec& sp = s.sampling;
  if (!sp.tunes_proposal())
    throw std::logic_error("tune_cross_entropy: not a cross_entropy proposal");
  const Pmf p(s.decel);
  const int N = s.followers, J = static_cast<int>(p.values().size());
  const int from = std::max(1, s.event.at_or_behind);
  std::vector<std::vector<double>> g(static_cast<std::size_t>(N), p.probabilities());
  const FollowerDraw crude(s, p, seed);  // lags and connectivity keep their true law
  const std::int64_t n = std::max<std::int64_t>(1, sp.pilot_samples);
  CrossEntropyResult out;
  std::vector<double> score(static_cast<std::size_t>(n)), weight(static_cast<std::size_t>(n));
  std::vector<int> index(static_cast<std::size_t>(n * N));
  for (int round = 0; round < sp.pilot_rounds && !out.reached; ++round) {
    const Proposal q(p, g, sp.alpha, N);
    // Each platoon writes only its own score, weight and draws (by index i), so the threads
    // that simulate them change no bit of what follows.
    parallel_for(
        n, threads,
        [&](std::int64_t i) {
          std::vector<FollowerParams> f = crude.draw_all(static_cast<std::uint64_t>(i));
          double w = 1;
          for (int l = 1; l <= N; ++l) {
            const double u =
                uniform01(seed, static_cast<std::uint64_t>(i), static_cast<std::uint32_t>(l),
                          Stream::pilot, static_cast<std::uint64_t>(round));
            const int j = q.index(l, u);
            index[static_cast<std::size_t>(i * N + l - 1)] = j;
            f[static_cast<std::size_t>(l - 1)].max_decel_mps2 =
                p.values()[static_cast<std::size_t>(j)];
            w *= q.ratio(l, j);
          }
          double worst = -std::numeric_limits<double>::infinity();
          ReferenceHooks hooks;
          hooks.observer = [&](std::int64_t, const std::vector<double>& x,
                               const std::vector<double>&, const std::vector<double>&) {
            for (int l = from; l <= N; ++l)
              worst = std::max(worst,
                               x[static_cast<std::size_t>(l)] - x[static_cast<std::size_t>(l - 1)]);
          };
          reference_run(s, D0_mps2, f, seed, static_cast<std::uint64_t>(i), hooks);
          score[static_cast<std::size_t>(i)] = worst;
          weight[static_cast<std::size_t>(i)] = w;
        },
        cancel);
    if (cancel && cancel->load()) throw Cancelled();
    out.pilot_samples += n;
    std::vector<double> sorted = score;
    const auto at = static_cast<std::ptrdiff_t>(std::min<double>(
        static_cast<double>(n - 1), std::floor((1 - sp.rho) * static_cast<double>(n))));
    std::nth_element(sorted.begin(), sorted.begin() + at, sorted.end());
    double level = sorted[static_cast<std::size_t>(at)];
    // A discrete pmf ties many scores: when the quantile does not rise above the last level,
    // the level becomes the smallest score above it (the multilevel step that always advances).
    if (!out.levels.empty() && level <= out.levels.back()) {
      double above = std::numeric_limits<double>::infinity();
      for (double x : score)
        if (x > out.levels.back()) above = std::min(above, x);
      if (above < std::numeric_limits<double>::infinity()) level = above;
    }
    if (level >= 0) {
      level = 0;
      out.reached = true;
    }
    out.levels.push_back(level);
    std::vector<std::vector<double>> freq(static_cast<std::size_t>(N),
                                          std::vector<double>(static_cast<std::size_t>(J), 0.0));
    double total = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      if (!(score[static_cast<std::size_t>(i)] >= level)) continue;
      const double w = weight[static_cast<std::size_t>(i)];
      total += w;
      for (int l = 0; l < N; ++l)
        freq[static_cast<std::size_t>(l)]
            [static_cast<std::size_t>(index[static_cast<std::size_t>(i * N + l)])] += w;
    }
    if (!(total > 0)) break;
    for (int l = 0; l < N; ++l)
      for (int j = 0; j < J; ++j) {
        double& gj = g[static_cast<std::size_t>(l)][static_cast<std::size_t>(j)];
        gj = kSmoothing * freq[static_cast<std::size_t>(l)][static_cast<std::size_t>(j)] / total +
             (1 - kSmoothing) * gj;
        gj = (1 - kUniformShare) * gj + kUniformShare / J;  // no value is ever ruled out
      }
  }
  for (const auto& row : g) out.table.insert(out.table.end(), row.begin(), row.end());
  return out;
}

Scenario tuned_scenario(const Scenario& s, double D0_mps2, std::uint64_t seed, int threads,
                        const std::atomic<bool>* cancel) {
  if (!s.sampling.tunes_proposal()) return s;
  return with_tuned_table(s, tune_cross_entropy(s, D0_mps2, seed, threads, cancel));
}

std::vector<Scenario> tuned_scenarios(const Experiment& e, int threads,
                                      const std::atomic<bool>* cancel) {
  std::vector<Scenario> out;
  for (double D0 : e.D0_mps2)
    out.push_back(tuned_scenario(e.scenario, D0, e.seed, threads, cancel));
  return out;
}

Scenario with_tuned_table(const Scenario& s, const CrossEntropyResult& r) {
  Scenario t = s;
  t.sampling.proposal = ProposalKind::table;
  t.sampling.table = r.table;
  t.sampling.pilot_samples_used = r.pilot_samples;
  return t;
}

Scenario tuned_scenario_cached(const std::string& key, const Scenario& s, double D0_mps2,
                               std::uint64_t seed) {
  if (!s.sampling.tunes_proposal()) return s;
  static std::mutex mutex;
  static std::map<std::pair<std::string, double>, Scenario> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find({key, D0_mps2});
    if (it != cache.end()) return it->second;
  }
  Scenario t = tuned_scenario(s, D0_mps2, seed);  // outside the lock: others keep running
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(std::make_pair(key, D0_mps2), std::move(t)).first->second;
}

}  // namespace platoon
