#include "kernel/batch_kernel.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/control_law.h"

namespace platoon {

// Each ISA's entries (kernel_<isa>.cpp: the ideal feed; kernel_measured_<isa>.cpp: the measured
// feeds and the draws' floor), in double and in float.
#define PLATOON_DECLARE_ISA(isa)                                     \
  void kernel_ideal_##isa(const KernelConfig&, BatchState&);         \
  void kernel_ideal_single_##isa(const KernelConfig&, BatchState&);  \
  void kernel_measured_##isa(const KernelConfig&, BatchState&);      \
  void kernel_measured_single_##isa(const KernelConfig&, BatchState&); \
  double kernel_draws_##isa(const KernelConfig&, BatchState&, DrawFloor);
PLATOON_DECLARE_ISA(sse2)
PLATOON_DECLARE_ISA(avx2)
PLATOON_DECLARE_ISA(avx512)
#undef PLATOON_DECLARE_ISA

namespace {

struct IsaEntry {
  const char* name;
  bool (*supported)();
  StepLoop ideal, ideal_single, measured, measured_single;
  DrawLoop draws;  //!< the radar noise's draws alone (BatchKernel::draw_floor)
  //! The entry for a feed and a precision.
  StepLoop loop(Feed f, bool single) const {
    if (f == Feed::ideal) return single ? ideal_single : ideal;
    return single ? measured_single : measured;
  }
};

#define PLATOON_ISA_ENTRY(isa, supported)                                                   \
  {#isa, supported, kernel_ideal_##isa, kernel_ideal_single_##isa, kernel_measured_##isa, \
   kernel_measured_single_##isa, kernel_draws_##isa}
const IsaEntry kIsas[] = {
    PLATOON_ISA_ENTRY(avx512,
                      [] {
                        return __builtin_cpu_supports("avx512f") &&
                               __builtin_cpu_supports("avx512dq") &&
                               __builtin_cpu_supports("avx512vl") &&
                               __builtin_cpu_supports("avx512bw");
                      }),
    PLATOON_ISA_ENTRY(avx2, [] { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }),
    PLATOON_ISA_ENTRY(sse2, [] { return true; }),
};
#undef PLATOON_ISA_ENTRY

const IsaEntry* g_forced = nullptr;
bool g_full_horizon = false;

const IsaEntry& best_isa() {
  static const IsaEntry* best = [] {
    __builtin_cpu_init();
    // PLATOON_KERNEL_ISA=avx2 (say) caps the choice, e.g. to compare ISAs in a benchmark.
    const char* cap = std::getenv("PLATOON_KERNEL_ISA");
    for (const IsaEntry& e : kIsas)
      if (e.supported() && (!cap || !*cap || std::strcmp(cap, e.name) == 0)) return &e;
    return &kIsas[2];
  }();
  return g_forced ? *g_forced : *best;
}

}  // namespace

const char* kernel_isa() { return best_isa().name; }

std::vector<const char*> available_kernel_isas() {
  __builtin_cpu_init();
  std::vector<const char*> out;
  for (const IsaEntry& e : kIsas)
    if (e.supported()) out.push_back(e.name);
  return out;
}

void force_full_horizon(bool full) { g_full_horizon = full; }

void force_kernel_isa(const char* isa) {
  if (!isa || !*isa) {
    g_forced = nullptr;
    return;
  }
  __builtin_cpu_init();
  for (const IsaEntry& e : kIsas)
    if (std::strcmp(e.name, isa) == 0) {
      if (!e.supported()) throw std::invalid_argument(std::string("this CPU cannot run the ") + isa + " kernel");
      g_forced = &e;
      return;
    }
  throw std::invalid_argument(std::string("no kernel for instruction set '") + isa + "'");
}

template <class T>
void BlockMemory<T>::resize(const KernelConfig& k) {
  constexpr std::size_t W = kMaxBlockLanes;
  const auto vehicles = static_cast<std::size_t>(k.followers + 2);
  const auto senders = static_cast<std::size_t>(k.followers + 1);
  const auto links = static_cast<std::size_t>(k.followers) * static_cast<std::size_t>(k.r > 0 ? k.r : 1);
  records.assign(vehicles * kFields * W, T{});
  delay.assign(k.brakes() ? static_cast<std::size_t>(k.dynamics.actuator.slots()) * senders * W : 0, T{});
  ring.assign(static_cast<std::size_t>(k.ring_slots) * senders * kRingFields * W, T{});
  held.assign(k.feed == Feed::lossy ? links * kHeldFields * W : 0, T{});
  zeros.assign(W, T{});
  noise.assign(k.noise() ? vehicles * 2 * W : 0, 0.0f);
  // Draws of a step: one per link (loss) or per two followers (noise).
  const std::size_t draws = std::max(k.feed == Feed::lossy ? links : 0, k.noise() ? senders : 0);
  words.assign(draws * 4 * W, 0u);
  sample_lo.assign(W, 0u);
  sample_hi.assign(W, 0u);
  rv.assign(vehicles * W, 0.0);
  ct.assign(vehicles * W, 0.0);
  score.assign(vehicles * W, 0.0);
  steps.assign(W, 0.0);
  sample.assign(W, -1);
}
template struct BlockMemory<double>;
template struct BlockMemory<float>;

void BatchState::resize(const KernelConfig& k, int n_lanes, bool single) {
  followers = k.followers;
  lanes = n_lanes;
  padded = (n_lanes + kLanePadding - 1) / kLanePadding * kLanePadding;
  const std::size_t size = static_cast<std::size_t>(followers + 2) * padded;
  for (AlignedDoubles* m : {&D, &cs, &rv, &ct}) m->assign(size, 0.0);
  const bool lane_lags = k.informed();
  for (AlignedDoubles* m : {&gain0, &gain1, &gain2}) m->assign(lane_lags ? size : 0, 0.0);
  connected.assign(k.mixed() ? size : 0, 1.0);
  truck.assign(k.brakes() ? size : 0, 0.0);
  score.assign(size, 0.0);
  sample_lo.assign(static_cast<std::size_t>(padded), 0u);
  sample_hi.assign(static_cast<std::size_t>(padded), 0u);
  if (single)
    block_single.resize(k);
  else
    block.resize(k);
}

namespace {

FollowerDraw make_draw(const Scenario& s, std::uint64_t seed) {
  const Pmf pmf(s.decel);
  if (!s.sampling.importance()) return FollowerDraw(s, pmf, seed);
  Proposal trucks;
  if (s.trucks.present())
    trucks = Proposal::from_spec(Pmf(s.trucks.decel), s.sampling, s.followers);
  return FollowerDraw(s, pmf, seed, Proposal::from_spec(pmf, s.sampling, s.followers), trucks);
}

}  // namespace

BatchKernel::BatchKernel(const Scenario& s, double D0_mps2, std::uint64_t seed, int lanes)
    : cfg_(KernelConfig::make(s, D0_mps2, seed)),
      draw_(make_draw(s, seed)),
      weighted_(s.sampling.importance() || s.event.at_or_behind > 1),
      event_from_(s.event.at_or_behind),
      weight_(static_cast<std::size_t>(lanes > 0 ? lanes : 1), 1.0),
      pilot_samples_(s.sampling.pilot_samples_used) {
  if (lanes < 1) throw std::invalid_argument("BatchKernel: lanes must be >= 1");
  if (s.sampling.importance())
    for (const auto& row : Proposal::from_spec(Pmf(s.decel), s.sampling, s.followers).rows())
      proposal_.insert(proposal_.end(), row.begin(), row.end());
  single_ = s.precision == Precision::single_precision;
  state_.resize(cfg_, lanes, single_);
  // The early exit: double on the ideal feed, where its proof applies (HorizonBound::applies).
  if (!single_ && cfg_.feed == Feed::ideal && !cfg_.brakes()) horizon_ = HorizonBound::make(s);
}

void BatchKernel::keep_score(int from) {
  if (from < 1 || from > cfg_.followers)
    throw std::invalid_argument("BatchKernel::keep_score: a link 1..followers");
  if (single_) throw std::logic_error("BatchKernel::keep_score: the score is kept in double");
  cfg_.score_from = from;
}

double BatchKernel::score(int lane) const {
  double worst = -std::numeric_limits<double>::infinity();
  for (int l = std::max(1, cfg_.score_from); l <= cfg_.followers; ++l)
    worst = std::max(worst, score(lane, l));
  return worst;
}

void BatchKernel::draw_lanes(std::uint64_t first, int count, const int* decel_index) {
  BatchState& st = state_;
  const int L = st.padded, N = cfg_.followers;  // the padding lanes too: a block may run them
  for (int i = 0; i <= N + 1; ++i) std::fill_n(st.row(st.D, i), L, cfg_.D0_mps2);
  if (!st.gain0.empty()) {  // the leader's and the sentinel's: the scenario's lag
    const bool exact = cfg_.options.integrator == Integrator::exact;
    for (int i : {0, N + 1}) {
      std::fill_n(st.row(st.gain0, i), L, exact ? cfg_.step.decay : cfg_.step.rk4_gain);
      std::fill_n(st.row(st.gain1, i), L, cfg_.step.v_gain);
      std::fill_n(st.row(st.gain2, i), L, cfg_.step.x_gain);
    }
  }
  for (int j = 0; j < L; ++j) {
    const std::uint64_t sample = first + static_cast<std::uint64_t>(j < count ? j : count - 1);
    st.sample_lo[static_cast<std::size_t>(j)] = static_cast<std::uint32_t>(sample);
    st.sample_hi[static_cast<std::size_t>(j)] = static_cast<std::uint32_t>(sample >> 32) & 0xffu;
  }
  // Every follower's parameters from the one draw (model/vehicle_draw.h): D_i always, the lag,
  // connectivity and the class where the batch keeps them. Lanes past count repeat the last
  // sample. Under importance sampling each lane's weight is the product of its followers'
  // likelihood ratios, in follower order 1..N (run set them to 1).
  for (int i = 1; i <= N; ++i) {
    for (int j = 0; j < L; ++j) {
      const std::uint64_t sample = first + static_cast<std::uint64_t>(j < count ? j : count - 1);
      const FollowerParams p = draw_.draw(sample, i);
      st.row(st.D, i)[j] =
          decel_index ? draw_.pmf(p.truck).values()[static_cast<std::size_t>(
                            decel_index[static_cast<std::size_t>(j < count ? j : count - 1) * N +
                                        static_cast<std::size_t>(i - 1)])]
                      : p.max_decel_mps2;
      if (j < count) weight_[static_cast<std::size_t>(j)] *= p.weight;
      if (!st.gain0.empty()) {
        const StepConstants c =
            p.tau_s == cfg_.tau_s ? cfg_.step : StepConstants::make(cfg_.step.h, p.tau_s);
        const bool exact = cfg_.options.integrator == Integrator::exact;
        st.row(st.gain0, i)[j] = exact ? c.decay : c.rk4_gain;
        st.row(st.gain1, i)[j] = c.v_gain;
        st.row(st.gain2, i)[j] = c.x_gain;
      }
      if (!st.connected.empty()) st.row(st.connected, i)[j] = p.connected ? 1.0 : 0.0;
      if (!st.truck.empty()) st.row(st.truck, i)[j] = p.truck ? 1.0 : 0.0;
    }
  }
}

bool BatchKernel::run(std::uint64_t first, int count) { return run(first, count, nullptr); }

bool BatchKernel::run(std::uint64_t first, int count, const int* decel_index) {
  if (count < 1 || count > state_.lanes) throw std::invalid_argument("BatchKernel::run: bad count");
  count_ = count;
  // The early exit never where the score is kept: the score may still grow after a certificate.
  cfg_.horizon =
      horizon_.applies() && !g_full_horizon && cfg_.score_from == 0 ? &horizon_ : nullptr;
  std::fill(weight_.begin(), weight_.end(), 1.0);
  BatchState& st = state_;
  st.count = count;
  draw_lanes(first, count, decel_index);
  std::fill(st.cs.begin(), st.cs.end(), 0.0);
  std::fill(st.rv.begin(), st.rv.end(), 0.0);
  std::fill(st.ct.begin(), st.ct.end(), 0.0);
  st.cancelled = false;
  st.sample_steps = 0;
  best_isa().loop(cfg_.feed, single_)(cfg_, st);
  return !st.cancelled;
}

double BatchKernel::draw_floor(std::uint64_t first, int count, DrawFloor which) {
  if (count < 1 || count > state_.lanes)
    throw std::invalid_argument("BatchKernel::draw_floor: bad count");
  if (!cfg_.noise()) throw std::logic_error("BatchKernel::draw_floor: the radar is not noisy");
  state_.count = count;
  draw_lanes(first, count);  // the sample words
  return best_isa().draws(cfg_, state_, which);
}

void BatchKernel::add_to(Tally& t, std::vector<SampleRecord>* records) const {
  const int N = cfg_.followers;
  if (weighted_ && !t.weighted.on) {
    t.weighted = WeightedTally::kept(N, event_from_);
    t.weighted.proposal = proposal_;
    t.weighted.pilot_samples = pilot_samples_;
  }
  const double h = cfg_.step.h;
  for (int j = 0; j < count_; ++j) {
    int collisions = 0;
    double rv_sum = 0.0;
    bool in_event = false;
    const double w = weight_[static_cast<std::size_t>(j)];
    for (int l = 1; l <= N; ++l) {
      const double rv = state_.row(state_.rv, l)[j];
      if (state_.row(state_.cs, l)[j] != 0.0) {
        ++collisions;
        t.add_collision(l, state_.row(state_.ct, l)[j] * h, rv);
        if (weighted_) {
          in_event = in_event || l >= event_from_;
          t.weighted.add_link(l, w);
        }
      }
      rv_sum += rv;
    }
    const double severity = collisions > 0 ? rv_sum / collisions : 0.0;
    const Int128 units = ExactSum::fixed(severity);
    t.add_sample_units(collisions, units, severity);
    if (weighted_) t.weighted.add_sample(w, in_event, collisions, severity);
    if (records) {
      if (units > INT64_MAX || units < INT64_MIN)
        throw std::overflow_error("BatchKernel: a severity too large for a sample record");
      records->push_back({collisions, static_cast<std::int64_t>(units)});
    }
  }
}

SampleOutcome BatchKernel::outcome(int lane) const {
  SampleOutcome o;
  for (int l = 1; l <= cfg_.followers; ++l) {
    o.collided.push_back(state_.row(state_.cs, l)[lane] != 0.0);
    o.rv_mps.push_back(state_.row(state_.rv, l)[lane]);
    o.collision_step.push_back(static_cast<std::int64_t>(state_.row(state_.ct, l)[lane]));
  }
  return o;
}

}  // namespace platoon
