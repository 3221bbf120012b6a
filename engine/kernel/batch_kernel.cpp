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

void step_loop_sse2(const KernelConfig&, BatchState&);
void step_loop_avx2(const KernelConfig&, BatchState&);
void step_loop_avx512(const KernelConfig&, BatchState&);
void step_loop_single_sse2(const KernelConfig&, BatchState&);
void step_loop_single_avx2(const KernelConfig&, BatchState&);
void step_loop_single_avx512(const KernelConfig&, BatchState&);
void informed_loop_sse2(const KernelConfig&, BatchState&);
void informed_loop_avx2(const KernelConfig&, BatchState&);
void informed_loop_avx512(const KernelConfig&, BatchState&);
void informed_loop_single_sse2(const KernelConfig&, BatchState&);
void informed_loop_single_avx2(const KernelConfig&, BatchState&);
void informed_loop_single_avx512(const KernelConfig&, BatchState&);
double informed_draws_sse2(const KernelConfig&, BatchState&, DrawFloor);
double informed_draws_avx2(const KernelConfig&, BatchState&, DrawFloor);
double informed_draws_avx512(const KernelConfig&, BatchState&, DrawFloor);

namespace {

struct IsaEntry {
  const char* name;
  StepLoop loop;
  StepLoop single_loop;
  bool (*supported)();
  StepLoop informed;         //!< the informed path (kernel/informed_config.h)
  DrawLoop draws;            //!< its draws alone (BatchKernel::draw_floor)
  StepLoop informed_single;  //!< the informed path in float (precision single)
};

const IsaEntry kIsas[] = {
    {"avx512", step_loop_avx512, step_loop_single_avx512,
     [] {
       return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
              __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
     },
     informed_loop_avx512, informed_draws_avx512, informed_loop_single_avx512},
    {"avx2", step_loop_avx2, step_loop_single_avx2,
     [] { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); },
     informed_loop_avx2, informed_draws_avx2, informed_loop_single_avx2},
    {"sse2", step_loop_sse2, step_loop_single_sse2, [] { return true; }, informed_loop_sse2,
     informed_draws_sse2, informed_loop_single_sse2},
};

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

KernelConfig KernelConfig::make(const Scenario& s, double D0_mps2) {
  KernelConfig k;
  k.followers = s.followers;
  k.r = s.coordination == Coordination::none ? 0 : s.r;
  k.coordination = s.coordination;
  k.options = s.options;
  k.steps = s.steps();
  k.step = StepConstants::make(s.h_s, s.tau_s);
  k.ka = s.ka;
  k.kv = s.kv;
  k.kp = s.kp;
  const ControlLaw law{s.ka, s.kv, s.kp, s.d_m, s.hw_s};
  for (int q = 0; q <= k.r; ++q) {
    k.spacing_m.push_back(law.spacing_of(q));
    k.headway_s.push_back(law.headway_of(q));
  }
  k.D0_mps2 = D0_mps2;
  k.tau_s = s.tau_s;
  return k;
}

void BatchState::resize(int n_followers, int n_lanes, int min_stride) {
  followers = n_followers;
  lanes = n_lanes;
  padded = (n_lanes + kLanePadding - 1) / kLanePadding * kLanePadding;
  stride = padded < min_stride ? min_stride : padded;
  const std::size_t size = static_cast<std::size_t>(n_followers + 2) * stride;
  for (AlignedDoubles* m : {&x, &v, &a, &D, &cs, &rv, &ct}) m->assign(size, 0.0);
  u.assign(stride, 0.0);
  slots.assign(static_cast<std::size_t>(n_followers + 2) * 7 * kLanePadding, 0.0);
}

void BatchState::resize_single() {
  single_block.assign(static_cast<std::size_t>(followers + 2) * kSingleFields * kLanePadding, 0.0f);
}

namespace {

FollowerDraw make_draw(const Scenario& s, std::uint64_t seed) {
  const Pmf pmf(s.decel);
  if (!s.sampling.importance()) return FollowerDraw(s, pmf, seed);
  return FollowerDraw(s, pmf, seed, Proposal::from_spec(pmf, s.sampling, s.followers));
}

}  // namespace

BatchKernel::BatchKernel(const Scenario& s, double D0_mps2, std::uint64_t seed, int lanes)
    : cfg_(KernelConfig::make(s, D0_mps2)),
      draw_(make_draw(s, seed)),
      weighted_(s.sampling.importance() || s.event.at_or_behind > 1),
      event_from_(s.event.at_or_behind),
      weight_(static_cast<std::size_t>(lanes > 0 ? lanes : 1), 1.0),
      pilot_samples_(s.sampling.pilot_samples_used),
      seed_(seed),
      v0_mps_(s.v0_mps),
      gap0_m_(s.d_m + s.hw_s * s.v0_mps) {
  if (lanes < 1) throw std::invalid_argument("BatchKernel: lanes must be >= 1");
  if (s.sampling.importance())
    for (const auto& row : Proposal::from_spec(Pmf(s.decel), s.sampling, s.followers).rows())
      proposal_.insert(proposal_.end(), row.begin(), row.end());
  cfg_.info = InformedConfig::make(s, seed);
  state_.resize(s.followers, lanes);
  // Single precision runs the fast path's float loop on the ideal channel, the informed loop's
  // float twin (kernel/informed_steps.inc) otherwise.
  single_ = s.precision == Precision::single_precision;
  if (single_ && !cfg_.info.on)
    state_.resize_single();
  else if (!single_)
    horizon_ = HorizonBound::make(s);
  if (cfg_.info.on) {  // one tile's lanes, in rows exactly one tile long
    const int tile = informed_tile_lanes(single_, s.options.followers_stop_at_rest);
    tile_.resize(s.followers, std::min(lanes, tile), tile);
    tile_.info.resize(cfg_.info, s.followers, cfg_.r, tile_.stride, single_);
  }
  if (cfg_.info.on && horizon_.applies())
    throw std::logic_error("BatchKernel: the horizon bound holds only on the fast path");
}

bool BatchKernel::run(std::uint64_t first, int count) {
  if (count < 1 || count > state_.lanes) throw std::invalid_argument("BatchKernel::run: bad count");
  count_ = count;
  cfg_.horizon = horizon_.applies() && !g_full_horizon ? &horizon_ : nullptr;
  std::fill(weight_.begin(), weight_.end(), 1.0);
  if (!cfg_.info.on) return run_lanes(state_, first, count, 0);
  // The informed path: tile after tile, each tile's outcome rows into the batch's.
  state_.count = count;
  state_.cancelled = !for_each_tile(count, [&](int lane0, int n) {
    if (!run_lanes(tile_, first + static_cast<std::uint64_t>(lane0), n, lane0)) return false;
    for (int i = 0; i <= cfg_.followers + 1; ++i)
      for (AlignedDoubles BatchState::*m : {&BatchState::cs, &BatchState::rv, &BatchState::ct})
        std::copy_n(tile_.row(tile_.*m, i), n, state_.row(state_.*m, i) + lane0);
    return true;
  });
  state_.sample_steps = cfg_.steps * count;
  return !state_.cancelled;
}

bool BatchKernel::run_lanes(BatchState& st, std::uint64_t first, int count, int lane0) {
  st.count = count;
  const int L = st.padded, N = cfg_.followers;  // the padding lanes too: a step loop may run them
  const InformedConfig& info = cfg_.info;
  const double a0 = cfg_.options.leader_lag ? 0.0 : (v0_mps_ > 0 ? -cfg_.D0_mps2 : 0.0);
  for (int i = 0; i <= N + 1; ++i) {
    double* x = st.row(st.x, i);
    double* v = st.row(st.v, i);
    double* a = st.row(st.a, i);
    double* D = st.row(st.D, i);
    for (int j = 0; j < L; ++j) {
      const bool vehicle = i <= N;
      x[j] = vehicle ? -i * gap0_m_ : -std::numeric_limits<double>::infinity();
      v[j] = vehicle ? v0_mps_ : 0.0;
      a[j] = i == 0 ? a0 : 0.0;
      D[j] = cfg_.D0_mps2;
    }
  }
  // Every follower's parameters from the one draw (model/vehicle_draw.h): D_i always, tau_i and
  // connectivity for the informed path. Lanes past count repeat the last sample.
  // Under importance sampling each lane's weight is the product of its followers' likelihood
  // ratios, in follower order 1..N (run set them to 1).
  for (int i = 1; i <= N; ++i) {
    double* D = st.row(st.D, i);
    for (int j = 0; j < L; ++j) {
      const std::uint64_t sample = first + static_cast<std::uint64_t>(j < count ? j : count - 1);
      if (!info.on) {
        const FollowerParams p = draw_.draw(sample, i);
        D[j] = p.max_decel_mps2;
        if (j < count) weight_[static_cast<std::size_t>(lane0 + j)] *= p.weight;
        continue;
      }
      const FollowerParams p = draw_.draw(sample, i);
      D[j] = p.max_decel_mps2;
      if (j < count) weight_[static_cast<std::size_t>(lane0 + j)] *= p.weight;
      const StepConstants c =
          p.tau_s == cfg_.tau_s ? cfg_.step : StepConstants::make(cfg_.step.h, p.tau_s);
      const bool exact = cfg_.options.integrator == Integrator::exact;
      st.row(st.info.gain0, i)[j] = exact ? c.decay : c.rk4_gain;
      st.row(st.info.gain1, i)[j] = c.v_gain;
      st.row(st.info.gain2, i)[j] = c.x_gain;
      if (info.mixed()) st.row(st.info.connected, i)[j] = p.connected ? 1.0 : 0.0;
    }
  }
  if (info.on) init_informed(st, first, count);
  std::fill(st.cs.begin(), st.cs.end(), 0.0);
  std::fill(st.rv.begin(), st.rv.end(), 0.0);
  std::fill(st.ct.begin(), st.ct.end(), 0.0);
  st.cancelled = false;
  st.sample_steps = 0;
  if (info.on)
    (single_ ? best_isa().informed_single : best_isa().informed)(cfg_, st);
  else
    (single_ ? best_isa().single_loop : best_isa().loop)(cfg_, st);
  // No early exit in single precision or on the informed path: every sample runs every step.
  if (single_ || info.on) st.sample_steps = cfg_.steps * count;
  return !st.cancelled;
}

double BatchKernel::draw_floor(std::uint64_t first, int count, DrawFloor which) {
  if (count < 1 || count > state_.lanes)
    throw std::invalid_argument("BatchKernel::draw_floor: bad count");
  if (!cfg_.info.on) throw std::logic_error("BatchKernel::draw_floor: not the informed path");
  double sum = 0;
  for_each_tile(count, [&](int lane0, int n) {                           // run's tiles
    init_informed(tile_, first + static_cast<std::uint64_t>(lane0), n);  // the sample words
    sum += best_isa().draws(cfg_, tile_, which);
    return true;
  });
  return sum;
}

void BatchKernel::init_informed(BatchState& st, std::uint64_t first, int count) {
  InformedRows& rows = st.info;
  const InformedConfig& info = cfg_.info;
  const int L = st.stride, N = cfg_.followers;
  const double h = cfg_.step.h;
  for (int j = 0; j < L; ++j) {
    const std::uint64_t sample = first + static_cast<std::uint64_t>(j < count ? j : count - 1);
    rows.sample_lo[j] = static_cast<std::uint32_t>(sample);
    rows.sample_hi[j] = static_cast<std::uint32_t>(sample >> 32) & 0xffu;
  }
  // The steady past (model/information_channel.h): message m < 0 of vehicle i was sent at step
  // m B with x = x_i(0) + v0 (m B h), v = v0, a = 0. The ring holds m = -S .. -1 (its S slots,
  // kernel/informed_config.cpp), each link the newest that arrived before step 0,
  // m = floor((-1 - L) / B) = -C.
  const std::int64_t B = info.beacon_steps();
  const std::int64_t C = info.latency_steps() / B + 1;
  const std::int64_t S = info.ring_slots;
  const auto past = [&](int i, std::int64_t m) {
    return -i * gap0_m_ + v0_mps_ * (static_cast<double>(m * B) * h);
  };
  for (std::int64_t m = -S; m < 0; ++m) {
    const std::int64_t slot = m + S;  // m mod S for m in -S .. -1
    for (int i = 0; i <= N; ++i) {
      const std::size_t at = (static_cast<std::size_t>(slot) * (N + 1) + i) * L;
      std::fill_n(rows.ring_x.begin() + at, L, past(i, m));
      std::fill_n(rows.ring_v.begin() + at, L, v0_mps_);
      std::fill_n(rows.ring_a.begin() + at, L, 0.0);
    }
  }
  if (info.feed == Feed::lossy) {
    for (int i = 1; i <= N; ++i)
      for (int q = 1; q <= cfg_.r && q <= i; ++q) {
        const std::size_t at = (static_cast<std::size_t>(i - 1) * cfg_.r + (q - 1)) * L;
        std::fill_n(rows.held_x.begin() + at, L, past(i - q, -C));
        std::fill_n(rows.held_v.begin() + at, L, v0_mps_);
        std::fill_n(rows.held_a.begin() + at, L, 0.0);
        std::fill_n(rows.held_sent.begin() + at, L, static_cast<double>(-C * B));
      }
    std::fill(rows.chain_bad.begin(), rows.chain_bad.end(), 0.0);
  }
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
