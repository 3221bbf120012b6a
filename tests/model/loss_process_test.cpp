// model/loss_process.h: loss rates and burst lengths against their parameters, monotone coupling.
#include "model/loss_process.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "loss_measure.h"

using namespace platoon;
using platoon::test::measure;
using platoon::test::Measured;

TEST_CASE("bernoulli: the loss rate is p", "[loss]") {
  CommsSpec c;
  c.loss = LossModel::bernoulli;
  c.loss_p = 0.3;
  std::int64_t lost = 0, total = 0;
  for (std::uint64_t sample = 0; sample < 100; ++sample)
    for (int q = 1; q <= 2; ++q)
      for (bool l : loss_pattern(c, 4, sample, 5, q, 1000)) {
        lost += l;
        ++total;
      }
  const double rate = static_cast<double>(lost) / static_cast<double>(total);
  CHECK(std::abs(rate - 0.3) < 4 * std::sqrt(0.3 * 0.7 / static_cast<double>(total)));
}

TEST_CASE("bernoulli: a larger p loses a superset (monotone coupling)", "[loss]") {
  CommsSpec lo, hi;
  lo.loss = hi.loss = LossModel::bernoulli;
  lo.loss_p = 0.2;
  hi.loss_p = 0.21;
  int extra = 0;
  for (std::uint64_t sample = 0; sample < 50; ++sample) {
    const auto a = loss_pattern(lo, 8, sample, 3, 1, 2000),
               b = loss_pattern(hi, 8, sample, 3, 1, 2000);
    for (std::size_t m = 0; m < a.size(); ++m) {
      REQUIRE((!a[m] || b[m]));  // lost at p => lost at p'
      extra += b[m] && !a[m];
    }
  }
  CHECK(extra > 0);  // and p' loses some more
}

TEST_CASE("gilbert_elliott: loss rate and mean burst length", "[loss]") {
  CommsSpec c;
  c.loss = LossModel::gilbert_elliott;
  c.p_gb = 0.05;
  c.p_bg = 0.25;  // mean burst 4 messages; stationary loss 0.05 / 0.3 = 1/6
  const int chains = 400, cut = 2000, tail = 200;  // (0.75)^200: no burst is cut short
  std::vector<double> rate(chains);
  std::int64_t bursts = 0, burst_messages = 0;
  for (int k = 0; k < chains; ++k) {
    const auto lost =
        loss_pattern(c, 21, static_cast<std::uint64_t>(k / 4), 2 + k % 4, 1, cut + tail);
    int n_lost = 0;
    for (int m = 0; m < cut; ++m) n_lost += lost[m];
    rate[k] = n_lost / double(cut);
    // Bursts that start before `cut` (their length is independent of where they start).
    for (int m = 0; m < cut; ++m)
      if (lost[m] && (m == 0 || !lost[m - 1])) {
        int len = 0;
        while (lost[m + len]) ++len;
        ++bursts;
        burst_messages += len;
      }
  }
  // The chains are independent: the standard error of the mean rate from their spread.
  double mean = 0, var = 0;
  for (double r : rate) mean += r / chains;
  for (double r : rate) var += (r - mean) * (r - mean) / (chains - 1);
  CHECK(std::abs(mean - c.mean_loss()) < 4 * std::sqrt(var / chains));
  CHECK(c.mean_loss() == Approx(1.0 / 6));
  // Burst lengths are geometric with mean 1/p_bg and variance (1 - p_bg)/p_bg^2.
  const double burst = static_cast<double>(burst_messages) / static_cast<double>(bursts);
  CHECK(std::abs(burst - 1 / c.p_bg) <
        4 * std::sqrt((1 - c.p_bg) / (c.p_bg * c.p_bg) / static_cast<double>(bursts)));
}

TEST_CASE("gilbert_elliott: losses are monotone in e_bad given the chain", "[loss]") {
  CommsSpec lo;
  lo.loss = LossModel::gilbert_elliott;
  lo.p_gb = 0.1;
  lo.p_bg = 0.3;
  lo.e_good = 0.02;
  lo.e_bad = 0.6;
  CommsSpec hi = lo;
  hi.e_bad = 0.8;
  hi.e_good = 0.05;
  int extra = 0;
  for (std::uint64_t sample = 0; sample < 30; ++sample) {
    const auto a = loss_pattern(lo, 2, sample, 4, 2, 3000),
               b = loss_pattern(hi, 2, sample, 4, 2, 3000);
    for (std::size_t m = 0; m < a.size(); ++m) {
      REQUIRE((!a[m] || b[m]));
      extra += b[m] && !a[m];
    }
  }
  CHECK(extra > 0);
}

TEST_CASE("loss draws depend on the link and the message, not only the sample", "[loss]") {
  CommsSpec c;
  c.loss = LossModel::bernoulli;
  c.loss_p = 0.5;
  const auto a = loss_pattern(c, 1, 0, 3, 1, 200), b = loss_pattern(c, 1, 0, 3, 2, 200),
             d = loss_pattern(c, 1, 0, 4, 1, 200);
  CHECK(a != b);
  CHECK(a != d);
  CHECK(loss_index(2, 5) == ((std::uint64_t{2} << kLossMessageBits) | 5));
}

// Against p and 1 / p_bg over their ranges, not at one point: the measured rate and the mean burst
// length of many independent links, each within 4 standard errors.
namespace {


}  // namespace

TEST_CASE("bernoulli: loss rate p and mean burst 1 / (1 - p) over p in (0, 1)", "[loss]") {
  for (double p : {0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.97}) {
    CommsSpec c;
    c.loss = LossModel::bernoulli;
    c.loss_p = p;
    const int tail = static_cast<int>(std::ceil(std::log(1e-9) / std::log(p)));  // p^tail < 1e-9
    const Measured m = measure(c, 120, 1000, tail);
    INFO("p = " << p << ": rate " << m.rate << " +- " << m.rate_se << ", burst " << m.burst
                << " over " << m.bursts);
    // The rate's se from the binomial (the links are independent and so are the messages).
    CHECK(std::abs(m.rate - p) < 4 * std::sqrt(p * (1 - p) / (120.0 * 1000)));
    // Runs of losses are geometric: mean 1 / (1 - p), variance p / (1 - p)^2.
    CHECK(std::abs(m.burst - 1 / (1 - p)) <
          4 * std::sqrt(p / ((1 - p) * (1 - p)) / static_cast<double>(m.bursts)));
  }
}

TEST_CASE("bernoulli: p = 0 loses nothing, p = 1 everything", "[loss]") {
  CommsSpec c;
  c.loss = LossModel::bernoulli;
  c.loss_p = 0;
  for (bool l : loss_pattern(c, 9, 3, 2, 1, 5000)) REQUIRE_FALSE(l);
  c.loss_p = 1;
  for (bool l : loss_pattern(c, 9, 3, 2, 1, 5000)) REQUIRE(l);
}

TEST_CASE("bernoulli: monotone coupling along a whole ladder of p", "[loss]") {
  const std::vector<double> ladder = {0, 0.05, 0.1, 0.3, 0.5, 0.50001, 0.8, 0.95, 1};
  for (std::uint64_t sample = 0; sample < 20; ++sample)
    for (int q = 1; q <= 3; ++q) {
      std::vector<bool> previous;
      for (double p : ladder) {
        CommsSpec c;
        c.loss = LossModel::bernoulli;
        c.loss_p = p;
        const auto lost = loss_pattern(c, 13, sample, 4, q, 1500);
        if (!previous.empty())
          for (std::size_t m = 0; m < lost.size(); ++m) {
            INFO("sample " << sample << " q " << q << " p " << p << " message " << m);
            REQUIRE((!previous[m] || lost[m]));
          }
        previous = lost;
      }
    }
}

TEST_CASE("gilbert_elliott: stationary loss rate and mean burst 1 / p_bg over (p_gb, p_bg)",
          "[loss]") {
  // e_good = 0, e_bad = 1: a loss burst is a stay in Bad, geometric with mean 1 / p_bg.
  struct Case {
    double p_gb, p_bg;
  };
  for (const Case k : {Case{0.01, 0.1}, Case{0.1, 0.1}, Case{0.9, 0.1}, Case{0.2, 0.5},
                       Case{0.05, 0.9}, Case{0.5, 0.02}}) {
    CommsSpec c;
    c.loss = LossModel::gilbert_elliott;
    c.p_gb = k.p_gb;
    c.p_bg = k.p_bg;
    // The tail: (1 - p_bg)^tail below 1e-9 for every case.
    const int tail = static_cast<int>(std::ceil(std::log(1e-9) / std::log(1 - k.p_bg)));
    const Measured m = measure(c, 240, 2000, tail);
    const double mean = k.p_gb / (k.p_gb + k.p_bg);
    INFO("p_gb " << k.p_gb << " p_bg " << k.p_bg << ": rate " << m.rate << " +- " << m.rate_se
                 << " (want " << mean << "), burst " << m.burst << " over " << m.bursts);
    CHECK(c.mean_loss() == Approx(mean).epsilon(1e-15));
    CHECK(std::abs(m.rate - mean) < 4 * m.rate_se);
    CHECK(m.burst == m.bad_sojourn);  // with e = (0, 1) a loss burst is a stay in Bad
    CHECK(std::abs(m.burst - 1 / k.p_bg) <
          4 * std::sqrt((1 - k.p_bg) / (k.p_bg * k.p_bg) / static_cast<double>(m.bursts)));
  }
}

TEST_CASE("gilbert_elliott: with e_good, e_bad the rate is the formula's, the chain unchanged",
          "[loss]") {
  CommsSpec c;
  c.loss = LossModel::gilbert_elliott;
  c.p_gb = 0.1;
  c.p_bg = 0.25;
  c.e_good = 0.05;
  c.e_bad = 0.7;
  const Measured m = measure(c, 240, 2000, 120);
  const double stationary_bad = 0.1 / 0.35;
  INFO("rate " << m.rate << " +- " << m.rate_se << ", Bad " << m.bad_fraction << ", sojourn "
               << m.bad_sojourn << " over " << m.sojourns);
  CHECK(c.mean_loss() == Approx((0.1 * 0.7 + 0.25 * 0.05) / 0.35));
  CHECK(std::abs(m.rate - c.mean_loss()) < 4 * m.rate_se);
  // The chain's stays in Bad are geometric with mean 1 / p_bg whatever e_good and e_bad.
  CHECK(std::abs(m.bad_sojourn - 4.0) <
        4 * std::sqrt(0.75 / (0.25 * 0.25) / static_cast<double>(m.sojourns)));
  // The chain starts stationary: the fraction in Bad is p_gb / (p_gb + p_bg) from message 0 on.
  // (Its se is bounded above by the rate's spread scaled up: here by 4 se of a conservative
  // bound, the variance of the fraction of a 2-state chain with correlation 1 - p_gb - p_bg.)
  const double rho = 1 - 0.1 - 0.25;
  const double var_bad = stationary_bad * (1 - stationary_bad) * (1 + rho) / (1 - rho);
  CHECK(std::abs(m.bad_fraction - stationary_bad) < 4 * std::sqrt(var_bad / (240.0 * 2000)));
}
