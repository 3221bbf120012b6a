// sampling.method exact (issue 34): every combination of the followers' decelerations run through
// the batch kernel and weighted by its probability, against the independent sum of the scalar
// reference over the same combinations (tests/support/enumeration.h): P, N, S, every link's P and
// a narrower event's P to 1e-12, with zero standard errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kernel/simulate.h"
#include "model/enumeration.h"
#include "model/validate.h"
#include "stats/metrics.h"
#include "support/enumeration.h"

using namespace platoon;

namespace {

struct Exact {
  double P = 0, N = 0, S = 0;
  std::vector<double> link;
};

//! The reference's sums over every combination, `from` the event's first follower.
Exact reference_sums(const Scenario& s, double D0, int from) {
  Exact x;
  x.link.assign(static_cast<std::size_t>(s.followers), 0.0);
  test::for_each_platoon(s, D0, [&](const SampleOutcome& o, double w) {
    int c = 0;
    double rv = 0;
    bool event = false;
    for (int l = 1; l <= s.followers; ++l)
      if (o.collided[static_cast<std::size_t>(l - 1)]) {
        ++c;
        rv += o.rv_mps[static_cast<std::size_t>(l - 1)];
        x.link[static_cast<std::size_t>(l - 1)] += w;
        event = event || l >= from;
      }
    if (event) x.P += w;
    x.N += w * c;
    if (c > 0) x.S += w * rv / c;
  });
  return x;
}

Metrics exact_run(Scenario s, double D0, int threads) {
  s.sampling.method = SamplingMethod::exact;
  Experiment e;
  e.scenario = s;
  e.D0_mps2 = {D0};
  e.seed = 5;
  resolve_enumeration(e);
  validate(e, "test");
  RunControl c;
  c.threads = threads;
  return summarize(simulate(e, c).front());
}

}  // namespace

TEST_CASE("exact enumeration on the kernel equals the reference's sum to 1e-12",
          "[regression][enumeration][exact]") {
  struct Case {
    int followers, r, at_or_behind;
    double sigma, d, D0;
  };
  const Case cases[] = {{4, 1, 1, 1.2, 4, 7.25},  // the paper's pmf, P ~ 0.3
                        {4, 2, 2, 0.5, 4, 7.25},  // a narrower event
                        {3, 1, 1, 0.4, 6, 7.25},  // P ~ 8e-4
                        {3, 3, 3, 0.4, 2, 9.75}};
  for (const Case& c : cases) {
    Scenario s;
    s.followers = c.followers;
    s.r = c.r;
    s.d_m = c.d;
    s.T_s = 20;
    s.decel.sigma_mps2 = c.sigma;
    s.event.at_or_behind = c.at_or_behind;
    const Exact want = reference_sums(s, c.D0, c.at_or_behind);
    INFO("N " << c.followers << " r " << c.r << " event from " << c.at_or_behind << " sigma "
              << c.sigma << ": exact P " << want.P);
    const Metrics m = exact_run(s, c.D0, 1);
    CHECK(m.exact);
    CHECK(m.samples == enumeration_count(11, c.followers));
    CHECK(m.p_collision.mean == Approx(want.P).epsilon(1e-12).margin(1e-300));
    CHECK(m.expected_collisions.mean == Approx(want.N).epsilon(1e-12).margin(1e-300));
    CHECK(m.severity.mean == Approx(want.S).epsilon(1e-12).margin(1e-300));
    REQUIRE(m.link_p.size() == want.link.size());
    for (std::size_t l = 0; l < want.link.size(); ++l) {
      CHECK(m.link_p[l].mean == Approx(want.link[l]).epsilon(1e-12).margin(1e-300));
      CHECK(m.link_p[l].se == 0);
      CHECK(m.link_p[l].lo == m.link_p[l].mean);
      CHECK(m.link_p[l].hi == m.link_p[l].mean);
    }
    for (const Estimate* e : {&m.p_collision, &m.expected_collisions, &m.severity}) {
      CHECK(e->se == 0);
      CHECK(e->lo == e->mean);
      CHECK(e->hi == e->mean);
    }
    CHECK(std::string(interval_kind_name(m)) == "exact");
    CHECK(importance_warning(m).empty());
    // The same bits on any number of threads.
    const Metrics two = exact_run(s, c.D0, 2);
    CHECK(two.p_collision.mean == m.p_collision.mean);
    CHECK(two.severity.mean == m.severity.mean);
  }
}

TEST_CASE("exact enumeration: what else is random, and too many platoons, are refused by name",
          "[regression][enumeration][exact]") {
  const auto refusal = [](const Experiment& e) -> std::string {
    try {
      validate(e, "test");
    } catch (const FieldError& err) {
      return err.field() + ": " + err.detail();
    }
    return "";
  };
  Experiment e;
  e.scenario.followers = 4;
  e.scenario.sampling.method = SamplingMethod::exact;
  resolve_enumeration(e);
  CHECK(refusal(e).empty());
  Experiment loss = e;
  loss.scenario.comms.loss = LossModel::bernoulli;
  loss.scenario.comms.loss_p = 0.1;
  CHECK(refusal(loss).rfind("comms.loss:", 0) == 0);
  Experiment noise = e;
  noise.scenario.sensors.gap_noise_m = 0.1;
  CHECK(refusal(noise).rfind("sensors.gap_noise:", 0) == 0);
  Experiment speed_noise = e;
  speed_noise.scenario.sensors.rel_speed_noise_mps = 0.1;
  CHECK(refusal(speed_noise).rfind("sensors.rel_speed_noise:", 0) == 0);
  Experiment pen = e;
  pen.scenario.vehicles.connected = Connectivity::penetration;
  pen.scenario.vehicles.penetration = 0.5;
  CHECK(refusal(pen).rfind("vehicles.penetration:", 0) == 0);
  pen.scenario.vehicles.penetration = 1;  // every follower connected: nothing drawn
  CHECK(refusal(pen).empty());
  Experiment lag = e;
  lag.scenario.vehicles.lag = LagModel::uniform;
  lag.scenario.vehicles.tau_min_s = 0.4;
  lag.scenario.vehicles.tau_max_s = 0.6;
  CHECK(refusal(lag).rfind("vehicles.tau:", 0) == 0);
  Experiment big = e;
  big.scenario.followers = 7;
  big.scenario.r = 1;
  resolve_enumeration(big);
  const std::string why = refusal(big);
  CHECK(why.rfind("sampling.method:", 0) == 0);
  CHECK(why.find("1.949e+07") != std::string::npos);  // 11^7 = 19,487,171 platoons, named
  Experiment six = e;
  six.scenario.followers = 6;  // 1,771,561: allowed
  resolve_enumeration(six);
  CHECK(refusal(six).empty());
  CHECK(six.samples == 1771561);
}
