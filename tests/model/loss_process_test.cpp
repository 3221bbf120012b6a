// model/loss_process.h: loss rates and burst lengths against their parameters, monotone coupling.
#include "model/loss_process.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using namespace platoon;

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
  CHECK(std::abs(burst - 1 / c.p_bg) < 4 * std::sqrt((1 - c.p_bg) / (c.p_bg * c.p_bg) / static_cast<double>(bursts)));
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
