#include "kernel/batch_kernel.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/control_law.h"
#include "model/max_decel.h"

namespace platoon {

void step_loop_sse2(const KernelConfig&, BatchState&);
void step_loop_avx2(const KernelConfig&, BatchState&);
void step_loop_avx512(const KernelConfig&, BatchState&);

namespace {

struct IsaEntry {
  const char* name;
  StepLoop loop;
  bool (*supported)();
};

const IsaEntry kIsas[] = {
    {"avx512", step_loop_avx512,
     [] {
       return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
              __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
     }},
    {"avx2", step_loop_avx2, [] { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }},
    {"sse2", step_loop_sse2, [] { return true; }},
};

const IsaEntry* g_forced = nullptr;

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
  return k;
}

void BatchState::resize(int n_followers, int n_lanes) {
  followers = n_followers;
  lanes = n_lanes;
  const std::size_t size = static_cast<std::size_t>(n_followers + 2) * n_lanes;
  for (AlignedDoubles* m : {&x, &v, &a, &D, &cs, &rv, &ct}) m->assign(size, 0.0);
  u.assign(n_lanes, 0.0);
}

BatchKernel::BatchKernel(const Scenario& s, double D0_mps2, std::uint64_t seed, int lanes)
    : cfg_(KernelConfig::make(s, D0_mps2)),
      pmf_(s.decel),
      seed_(seed),
      v0_mps_(s.v0_mps),
      gap0_m_(s.d_m + s.hw_s * s.v0_mps) {
  if (lanes < 1) throw std::invalid_argument("BatchKernel: lanes must be >= 1");
  state_.resize(s.followers, lanes);
}

bool BatchKernel::run(std::uint64_t first, int count) {
  if (count < 1 || count > state_.lanes) throw std::invalid_argument("BatchKernel::run: bad count");
  count_ = count;
  BatchState& st = state_;
  const int L = st.lanes, N = cfg_.followers;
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
  for (int i = 1; i <= N; ++i) {
    double* D = st.row(st.D, i);
    for (int j = 0; j < L; ++j) D[j] = max_decel(pmf_, seed_, first + static_cast<std::uint64_t>(j < count ? j : count - 1), i);
  }
  std::fill(st.cs.begin(), st.cs.end(), 0.0);
  std::fill(st.rv.begin(), st.rv.end(), 0.0);
  std::fill(st.ct.begin(), st.ct.end(), 0.0);
  st.cancelled = false;
  best_isa().loop(cfg_, st);
  return !st.cancelled;
}

void BatchKernel::add_to(Tally& t, std::vector<SampleRecord>* records) const {
  const int N = cfg_.followers;
  const double h = cfg_.step.h;
  for (int j = 0; j < count_; ++j) {
    int collisions = 0;
    double rv_sum = 0.0;
    for (int l = 1; l <= N; ++l) {
      const double rv = state_.row(state_.rv, l)[j];
      if (state_.row(state_.cs, l)[j] != 0.0) {
        ++collisions;
        t.add_collision(l, state_.row(state_.ct, l)[j] * h, rv);
      }
      rv_sum += rv;
    }
    const double severity = collisions > 0 ? rv_sum / collisions : 0.0;
    const Int128 units = ExactSum::fixed(severity);
    t.add_sample_units(collisions, units, severity);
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
