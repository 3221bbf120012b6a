#pragma once
//! Test helper of the loss tests (loss_process_test.cpp, burst_spelling_test.cpp): the loss rate,
//! the burst lengths and the Bad sojourns measured on many independent links of a channel.

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "model/loss_process.h"

namespace platoon::test {

struct Measured {
  double rate = 0, rate_se = 0;  //!< the fraction lost, and its se from the links' spread
  double burst = 0;              //!< the mean length of the runs of losses (whole runs only)
  std::int64_t bursts = 0;       //!< how many runs were measured
  double bad_fraction = 0;       //!< Gilbert-Elliott: the fraction of messages sent in Bad
  double bad_sojourn = 0;        //!< Gilbert-Elliott: the mean length of the runs in Bad
  std::int64_t sojourns = 0;
};

//! `links` independent links (samples x receivers x q), `cut` messages each; runs that start
//! before `cut` are followed into a tail of `tail` messages so that none is cut short.
inline Measured measure(const CommsSpec& c, int links, int cut, int tail) {
  Measured out;
  std::vector<double> rate(static_cast<std::size_t>(links));
  std::int64_t burst_messages = 0, sojourn_messages = 0, bad_messages = 0;
  for (int k = 0; k < links; ++k) {
    const auto sample = static_cast<std::uint64_t>(k / 6);
    const int receiver = 3 + k % 3, q = 1 + (k / 3) % 2;
    LinkLoss link(LossParams::make(c));
    std::vector<bool> lost, bad;
    for (std::int64_t m = 0; m < cut + tail; ++m) {
      lost.push_back(link.lost(m, loss_uniforms(5, sample, receiver, q, m)));
      bad.push_back(link.bad());
    }
    REQUIRE(lost == loss_pattern(c, 5, sample, receiver, q, cut + tail));
    int n_lost = 0;
    for (int m = 0; m < cut; ++m) {
      n_lost += lost[m];
      bad_messages += bad[m];
      if (lost[m] && (m == 0 || !lost[m - 1])) {
        int len = 0;
        while (m + len < cut + tail && lost[m + len]) ++len;
        REQUIRE(m + len < cut + tail);  // the tail is long enough
        ++out.bursts;
        burst_messages += len;
      }
      if (bad[m] && (m == 0 || !bad[m - 1])) {
        int len = 0;
        while (m + len < cut + tail && bad[m + len]) ++len;
        REQUIRE(m + len < cut + tail);
        ++out.sojourns;
        sojourn_messages += len;
      }
    }
    rate[k] = n_lost / static_cast<double>(cut);
  }
  double mean = 0, var = 0;
  for (double r : rate) mean += r / links;
  for (double r : rate) var += (r - mean) * (r - mean) / (links - 1);
  out.rate = mean;
  out.rate_se = std::sqrt(var / links);
  out.burst =
      out.bursts ? static_cast<double>(burst_messages) / static_cast<double>(out.bursts) : 0;
  out.bad_fraction = static_cast<double>(bad_messages) / (static_cast<double>(links) * cut);
  out.bad_sojourn =
      out.sojourns ? static_cast<double>(sojourn_messages) / static_cast<double>(out.sojourns) : 0;
  return out;
}

}  // namespace platoon::test
