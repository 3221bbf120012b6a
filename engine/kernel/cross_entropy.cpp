#include "kernel/cross_entropy.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "core/parallel.h"
#include "core/pmf.h"
#include "core/rng.h"
#include "kernel/batch_kernel.h"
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
//! levels would stall. It also bounds the tuned proposal's weights (model/proposal.h).
constexpr double kUniformShare = kTunedUniformShare;
//! A mixture's shares: each mode's estimated P, plus this fraction of their sum spread evenly,
//! so that no mode the pilot reached is starved.
constexpr double kSpreadShare = 0.1;
//! Rounds a mixture's pilot waits for its other modes once one has reached the event: each
//! round's level is rho of the last, so a mode rho^2 as likely as the first is still tuned; one
//! rarer than that adds little to P, and the pilot costs at most two rounds more than a single
//! proposal's.
constexpr int kExtraRounds = 2;

//! One round's platoons drawn from a proposal: support indices (platoon-major) and weights.
struct PilotDraws {
  std::vector<int> index;
  std::vector<double> weight;
};

//! The pilot's proposal for each class: the trucks' is the same g over their own pmf
//! (model/vehicle_draw.h), and which follower is a truck is platoon i's crude draw.
struct ClassProposals {
  const Proposal& cars;
  const Proposal* trucks = nullptr;  //!< null without trucks
  const FollowerDraw* classes = nullptr;
};

//! Platoon i of round `round` draws follower l's index from the uniform of (seed, i, l,
//! Stream::pilot, round) and a mixture's component from vehicle 0's, over its class's proposal;
//! its weight is p / q (with trucks, the product of each follower's ratio in follower order, as
//! the kernel's draw multiplies them).
PilotDraws draw_round(const ClassProposals& qs, std::uint64_t seed, int round, std::int64_t n,
                      int threads, const std::atomic<bool>* cancel) {
  const Proposal& q = qs.cars;
  const int N = q.followers();
  PilotDraws d;
  d.index.assign(static_cast<std::size_t>(n * N), 0);
  d.weight.assign(static_cast<std::size_t>(n), 1.0);
  parallel_for(
      n, threads,
      [&](std::int64_t i) {
        const auto sample = static_cast<std::uint64_t>(i);
        const auto index = static_cast<std::uint64_t>(round);
        const int k =
            q.components() == 1 ? 0 : q.component(uniform01(seed, sample, 0, Stream::pilot, index));
        int* j = d.index.data() + static_cast<std::size_t>(i * N);
        double w = 1;  // with trucks: each follower's ratio over its class's proposal
        for (int l = 1; l <= N; ++l) {
          // One component with trucks (a mixture is refused with them, model/validate.cpp).
          const Proposal& ql = qs.trucks && qs.classes->draw(sample, l).truck ? *qs.trucks : q;
          j[l - 1] = ql.index(
              k, l, uniform01(seed, sample, static_cast<std::uint32_t>(l), Stream::pilot, index));
          if (qs.trucks) w *= ql.ratio(l, j[l - 1]);
        }
        d.weight[static_cast<std::size_t>(i)] = qs.trucks ? w : q.platoon_weight(j);
      },
      cancel);
  if (cancel && cancel->load()) throw Cancelled();
  return d;
}

//! The multilevel step of one round on its scores: the (1 - rho) quantile, or when that is not
//! above the last level (a discrete pmf ties scores) the smallest score above it; capped at 0.
double next_level(const std::vector<double>& score, double rho, const std::vector<double>& levels) {
  const auto n = static_cast<std::int64_t>(score.size());
  std::vector<double> sorted = score;
  const auto at = static_cast<std::ptrdiff_t>(
      std::min<double>(static_cast<double>(n - 1), std::floor((1 - rho) * static_cast<double>(n))));
  std::nth_element(sorted.begin(), sorted.begin() + at, sorted.end());
  double level = sorted[static_cast<std::size_t>(at)];
  if (!levels.empty() && level <= levels.back()) {
    double above = std::numeric_limits<double>::infinity();
    for (double x : score)
      if (x > levels.back()) above = std::min(above, x);
    if (above < std::numeric_limits<double>::infinity()) level = above;
  }
  return std::min(level, 0.0);
}

//! g updated from the weighted frequencies of the platoons whose score is >= level; false (g
//! unchanged) when their weights sum to 0.
bool update_rows(std::vector<std::vector<double>>& g, const PilotDraws& d,
                 const std::vector<double>& score, double level) {
  const int N = static_cast<int>(g.size()), J = static_cast<int>(g.front().size());
  std::vector<std::vector<double>> freq(static_cast<std::size_t>(N),
                                        std::vector<double>(static_cast<std::size_t>(J), 0.0));
  double total = 0;
  for (std::size_t i = 0; i < score.size(); ++i) {
    if (!(score[i] >= level)) continue;
    const double w = d.weight[i];
    total += w;
    for (int l = 0; l < N; ++l)
      freq[static_cast<std::size_t>(l)]
          [static_cast<std::size_t>(d.index[i * static_cast<std::size_t>(N) + l])] += w;
  }
  if (!(total > 0)) return false;
  for (int l = 0; l < N; ++l)
    for (int j = 0; j < J; ++j) {
      double& gj = g[static_cast<std::size_t>(l)][static_cast<std::size_t>(j)];
      gj = kSmoothing * freq[static_cast<std::size_t>(l)][static_cast<std::size_t>(j)] / total +
           (1 - kSmoothing) * gj;
      gj = (1 - kUniformShare) * gj + kUniformShare / J;  // no value is ever ruled out
    }
  return true;
}

//! Column l (0-based) of platoon-major per-link scores, or the event's score (the largest over
//! links from..N) with l < 0.
std::vector<double> score_of(const std::vector<double>& per_link, int N, int l, int from) {
  const std::size_t n = per_link.size() / static_cast<std::size_t>(N);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* s = per_link.data() + i * static_cast<std::size_t>(N);
    if (l >= 0) {
      out[i] = s[l];
      continue;
    }
    double worst = -std::numeric_limits<double>::infinity();
    for (int m = from; m <= N; ++m) worst = std::max(worst, s[m - 1]);
    out[i] = worst;
  }
  return out;
}

//! Followers whose link collided in a pilot platoon with no collision ahead of it (a way of the
//! event of its own): their count, per follower, added up over the rounds.
void count_own_collisions(const std::vector<double>& per_link, int N, int from,
                          std::vector<std::int64_t>& own) {
  for (std::size_t i = 0; i < per_link.size() / static_cast<std::size_t>(N); ++i) {
    const double* s = per_link.data() + i * static_cast<std::size_t>(N);
    for (int l = 1; l <= N; ++l)
      if (s[l - 1] >= 0) {
        if (l >= from) ++own[static_cast<std::size_t>(l - 1)];
        break;  // the first colliding link only
      }
  }
}

}  // namespace

namespace {

//! Checks the indices' length; the platoons they hold.
std::int64_t platoons_of(const Scenario& s, const std::vector<int>& indices) {
  const int N = s.followers;
  if (N < 1 || indices.size() % static_cast<std::size_t>(N) != 0)
    throw std::invalid_argument("score_platoons: indices must hold N per platoon");
  return static_cast<std::int64_t>(indices.size() / static_cast<std::size_t>(N));
}

//! Platoons per task of the kernel's scoring: a few batches, so that a round of a few thousand
//! platoons still spreads over the threads, and each task builds one kernel.
constexpr std::int64_t kScoreChunk = 1024;
constexpr int kScoreLanes = 256;

}  // namespace

std::vector<double> score_platoons(const Scenario& s, double D0_mps2, std::uint64_t seed,
                                   const std::vector<int>& indices, int threads,
                                   const std::atomic<bool>* cancel) {
  const std::int64_t n = platoons_of(s, indices);
  const int N = s.followers;
  // The platoons are the crude draw's samples with their D_l given; the score is kept in double
  // whatever the scenario's precision (the reference's, so the proposal is the same for both).
  Scenario crude = s;
  crude.sampling = SamplingSpec{};
  crude.precision = Precision::double_precision;
  std::vector<double> score(indices.size(), -std::numeric_limits<double>::infinity());
  const std::int64_t chunks = (n + kScoreChunk - 1) / kScoreChunk;
  parallel_for(
      chunks, threads,
      [&](std::int64_t c) {
        BatchKernel k(crude, D0_mps2, seed, kScoreLanes);
        k.keep_score(1);
        k.set_cancel(cancel);
        const std::int64_t end = std::min(n, (c + 1) * kScoreChunk);
        for (std::int64_t b = c * kScoreChunk; b < end; b += kScoreLanes) {
          const int count = static_cast<int>(std::min<std::int64_t>(kScoreLanes, end - b));
          if (!k.run(static_cast<std::uint64_t>(b), count,
                     indices.data() + static_cast<std::size_t>(b * N)))
            throw Cancelled();
          for (int j = 0; j < count; ++j)
            for (int l = 1; l <= N; ++l)
              score[static_cast<std::size_t>((b + j) * N + l - 1)] = k.score(j, l);
        }
      },
      cancel);
  if (cancel && cancel->load()) throw Cancelled();
  return score;
}

std::vector<double> score_platoons_reference(const Scenario& s, double D0_mps2,
                                             std::uint64_t seed, const std::vector<int>& indices,
                                             int threads, const std::atomic<bool>* cancel) {
  const std::int64_t n = platoons_of(s, indices);
  const int N = s.followers;
  const Pmf p(s.decel);
  const FollowerDraw crude(s, p, seed);  // lags, connectivity and classes keep their true law
  std::vector<double> score(indices.size(), -std::numeric_limits<double>::infinity());
  parallel_for(
      n, threads,
      [&](std::int64_t i) {
        std::vector<FollowerParams> f = crude.draw_all(static_cast<std::uint64_t>(i));
        for (int l = 1; l <= N; ++l) {
          FollowerParams& fl = f[static_cast<std::size_t>(l - 1)];
          fl.max_decel_mps2 = crude.pmf(fl.truck).values()[static_cast<std::size_t>(
              indices[static_cast<std::size_t>(i * N + l - 1)])];
        }
        double* mine = score.data() + static_cast<std::size_t>(i * N);
        ReferenceHooks hooks;
        hooks.observer = [&](std::int64_t, const std::vector<double>& x, const std::vector<double>&,
                             const std::vector<double>&) {
          for (int l = 1; l <= N; ++l)
            mine[l - 1] = std::max(
                mine[l - 1], x[static_cast<std::size_t>(l)] - x[static_cast<std::size_t>(l - 1)]);
          // Every step sees the flag, so a signal ends even a long platoon at once (issue 36).
          if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
        };
        reference_run(s, D0_mps2, f, seed, static_cast<std::uint64_t>(i), hooks);
      },
      cancel);
  if (cancel && cancel->load()) throw Cancelled();
  return score;
}

CrossEntropyResult tune_cross_entropy(const Scenario& s, double D0_mps2, std::uint64_t seed,
                                      int threads, const std::atomic<bool>* cancel,
                                      PilotScorer scorer) {
  const SamplingSpec& sp = s.sampling;
  if (!sp.tunes_proposal())
    throw std::logic_error("tune_cross_entropy: not a cross_entropy proposal");
  const Pmf p(s.decel);
  const int N = s.followers, J = static_cast<int>(p.values().size());
  const int from = std::max(1, s.event.at_or_behind);
  const std::int64_t n = std::max<std::int64_t>(1, sp.pilot_samples);
  const bool links = sp.modes == ProposalModes::links;
  // The ways of the event the pilot tunes for: the event as a whole (mode 0, the single
  // proposal's), and with links each of its links too (mode m >= 1: link from - 1 + m); g[m] is
  // mode m's rows.
  const int modes = links ? 1 + N - from + 1 : 1;
  const auto link_of = [&](int m) { return m == 0 ? -1 : from - 2 + m; };  // score_of's column
  std::vector<std::vector<std::vector<double>>> g(
      static_cast<std::size_t>(modes),
      std::vector<std::vector<double>>(static_cast<std::size_t>(N), p.probabilities()));
  std::vector<std::vector<double>> levels(static_cast<std::size_t>(modes));
  std::vector<char> reached(static_cast<std::size_t>(modes), 0), stalled = reached;
  std::vector<double> estimate(static_cast<std::size_t>(modes), 0.0);
  std::vector<std::int64_t> own(static_cast<std::size_t>(N), 0);
  const auto proposal_of = [&](const std::vector<char>* only) {
    std::vector<Proposal> parts;
    std::vector<double> shares;
    for (int m = 0; m < modes; ++m) {
      if (only && !(*only)[static_cast<std::size_t>(m)]) continue;
      parts.emplace_back(p, g[static_cast<std::size_t>(m)], sp.alpha, N);
      shares.push_back(1.0);
    }
    return Proposal::mixture(parts, shares);
  };
  CrossEntropyResult out;
  int first_reached = -1;  // the round in which the first mode reached the event
  const auto waiting = [&](int round) {
    if (links && first_reached >= 0 && round > first_reached + kExtraRounds) return false;
    for (int m = 0; m < modes; ++m)
      if (!reached[static_cast<std::size_t>(m)] && !stalled[static_cast<std::size_t>(m)])
        return true;
    return false;
  };
  // With trucks, each follower tilted over its own class's pmf by the same g (one mode only).
  const bool classes = s.trucks.present();
  const Pmf truck_pmf = classes ? Pmf(s.trucks.decel) : p;
  const FollowerDraw crude(s, p, seed);
  const auto score_round = scorer == PilotScorer::kernel ? score_platoons : score_platoons_reference;
  for (int round = 0; round < sp.pilot_rounds && waiting(round); ++round) {
    const Proposal q = proposal_of(nullptr);  // every mode, equal shares, while tuning
    const Proposal qt = classes ? Proposal(truck_pmf, g[0], sp.alpha, N) : Proposal();
    const PilotDraws d =
        draw_round({q, classes ? &qt : nullptr, &crude}, seed, round, n, threads, cancel);
    const std::vector<double> per_link = score_round(s, D0_mps2, seed, d.index, threads, cancel);
    out.pilot_samples += n;
    count_own_collisions(per_link, N, from, own);
    double lowest = 0;
    for (int m = 0; m < modes; ++m) {
      const auto mi = static_cast<std::size_t>(m);
      const std::vector<double> score = score_of(per_link, N, link_of(m), from);
      if (reached[mi] || stalled[mi]) {  // kept as it is; its estimate from this round's draws
        double hit = 0;
        for (std::size_t i = 0; i < score.size(); ++i) hit += score[i] >= 0 ? d.weight[i] : 0.0;
        estimate[mi] = hit / static_cast<double>(n);
        lowest = std::min(lowest, levels[mi].empty() ? 0.0 : levels[mi].back());
        continue;
      }
      const double level = next_level(score, sp.rho, levels[mi]);
      // A mode of a mixture whose level cannot rise (no score above the last) is not waited for;
      // the single proposal keeps its rounds as it always did.
      if (links && !levels[mi].empty() && level <= levels[mi].back()) stalled[mi] = 1;
      levels[mi].push_back(level);
      reached[mi] = level >= 0;
      lowest = std::min(lowest, level);
      if (!update_rows(g[mi], d, score, level)) stalled[mi] = 1;  // no weight at the level
      double hit = 0;
      for (std::size_t i = 0; i < score.size(); ++i) hit += score[i] >= 0 ? d.weight[i] : 0.0;
      estimate[mi] = hit / static_cast<double>(n);
    }
    out.levels.push_back(lowest);
    if (first_reached < 0 && std::any_of(reached.begin(), reached.end(), [](char r) { return r; }))
      first_reached = round;
  }
  out.reached = std::any_of(reached.begin(), reached.end(), [](char r) { return r != 0; });
  // The mixture: the event-wide proposal (what a single proposal would be, so the mixture covers
  // whatever it covers) and each link the pilot reached, shared by their estimated P.
  std::vector<int> keep = {0};
  for (int m = 1; m < modes; ++m)
    if (reached[static_cast<std::size_t>(m)]) keep.push_back(m);
  double sum = 0;
  for (int m : keep) sum += estimate[static_cast<std::size_t>(m)];
  for (int m : keep) {
    for (const auto& row : g[static_cast<std::size_t>(m)])
      out.table.insert(out.table.end(), row.begin(), row.end());
    if (keep.size() > 1)
      out.shares.push_back(sum > 0 ? estimate[static_cast<std::size_t>(m)] +
                                         kSpreadShare * sum / static_cast<double>(keep.size())
                                   : 1.0);
  }
  if (links) {
    out.modes.reserve(keep.size());
    for (int m : keep) out.modes.push_back(m == 0 ? 0 : from - 1 + m);
  }
  // A follower that collides of its own in the pilot but whose proposal is hardly tilted: the
  // product form may have tuned for another way of the event and can miss this one.
  SamplingSpec tuned = sp;
  tuned.proposal = ProposalKind::table;
  tuned.table = out.table;
  tuned.shares = out.shares;
  const std::vector<std::vector<double>> rows = Proposal::from_spec(p, tuned, N).rows();
  for (int l = from; l <= N; ++l) {
    const auto li = static_cast<std::size_t>(l - 1);
    if (own[li] == 0) continue;
    double tv = 0;
    for (int j = 0; j < J; ++j)
      tv += std::abs(rows[li][static_cast<std::size_t>(j)] -
                     p.probabilities()[static_cast<std::size_t>(j)]);
    tv /= 2;
    if (tv < kUntiltedDistance)
      out.warnings.push_back(fmt::format(
          "cross-entropy pilot: follower {} collided of its own (no collision ahead of it) in {} "
          "pilot platoon(s), but its proposal is hardly tilted (total variation {:.3f} from the "
          "pmf): the estimate may miss that way of the event; sampling.modes = links tunes one "
          "proposal per colliding link",
          l, own[li], tv));
  }
  return out;
}

Scenario tuned_scenario(const Scenario& s, double D0_mps2, std::uint64_t seed, int threads,
                        const std::atomic<bool>* cancel, std::vector<std::string>* warnings) {
  if (!s.sampling.tunes_proposal()) return s;
  const CrossEntropyResult r = tune_cross_entropy(s, D0_mps2, seed, threads, cancel);
  if (warnings) warnings->insert(warnings->end(), r.warnings.begin(), r.warnings.end());
  return with_tuned_table(s, r);
}

std::vector<Scenario> tuned_scenarios(const Experiment& e, int threads,
                                      const std::atomic<bool>* cancel,
                                      std::vector<std::string>* warnings) {
  std::vector<Scenario> out;
  for (double D0 : e.D0_mps2) {
    std::vector<std::string> mine;
    out.push_back(tuned_scenario(e.scenario, D0, e.seed, threads, cancel, &mine));
    if (warnings)
      for (const std::string& w : mine) warnings->push_back(fmt::format("D0 = {:g}: {}", D0, w));
  }
  return out;
}

Scenario with_tuned_table(const Scenario& s, const CrossEntropyResult& r) {
  Scenario t = s;
  t.sampling.proposal = ProposalKind::table;
  t.sampling.table = r.table;
  t.sampling.shares = r.shares;
  t.sampling.pilot_samples_used = r.pilot_samples;
  return t;
}

Scenario tuned_scenario_cached(const std::string& key, const Scenario& s, double D0_mps2,
                               std::uint64_t seed, const std::atomic<bool>* cancel) {
  if (!s.sampling.tunes_proposal()) return s;
  static std::mutex mutex;
  static std::map<std::pair<std::string, double>, Scenario> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find({key, D0_mps2});
    if (it != cache.end()) return it->second;
  }
  Scenario t = tuned_scenario(s, D0_mps2, seed, 1, cancel);  // outside the lock
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(std::make_pair(key, D0_mps2), std::move(t)).first->second;
}

}  // namespace platoon
