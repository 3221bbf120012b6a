// model/burst_spelling.h: a Gilbert-Elliott channel given as a mean loss and a mean burst in
// seconds maps exactly onto p_gb, p_bg (the formula's mean loss and 1/p_bg messages times the
// period), the simulated chain shows that loss and those bursts, and inputs outside the domain are
// refused naming the field.
#include "model/burst_spelling.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "loss_measure.h"
#include "model/validate.h"

using namespace platoon;

namespace {

Experiment seconds_spelling(double mean_loss, double burst_s, double beacon_s) {
  Experiment e;
  e.scenario.comms.loss = LossModel::gilbert_elliott;
  e.scenario.comms.beacon_s = beacon_s;
  e.scenario.comms.given_mean_loss = mean_loss;
  e.scenario.comms.given_burst_s = burst_s;
  return e;
}

void refused(Experiment e, const std::string& field, const std::string& words) {
  try {
    resolve_burst_spelling(e, "test");
    FAIL("accepted");
  } catch (const FieldError& err) {
    CHECK(err.field() == field);
    CHECK_THAT(err.what(), Catch::Contains(words));
    CHECK_THAT(err.what(), Catch::StartsWith("test: "));
  }
}

}  // namespace

TEST_CASE("burst spelling: the mean loss and burst map onto p_gb, p_bg by the formula",
          "[loss][burst]") {
  // The example at a 0.1 s beacon: 10 messages a burst, P(Bad) = 0.2.
  Experiment e = seconds_spelling(0.2, 1.0, 0.1);
  resolve_burst_spelling(e, "test");
  const CommsSpec& c = e.scenario.comms;
  CHECK(c.p_bg == 0.1);
  CHECK(c.p_gb == 0.025);  // 0.1 * 0.2 / 0.8, written as the per-message spelling would
  CHECK(!c.given_mean_loss);
  CHECK(!c.given_burst_s);
  CHECK(c.mean_loss() == Approx(0.2).epsilon(1e-14));
  // A grid of (loss, burst, period, e_good, e_bad): the formula's mean loss and 1/p_bg messages
  // of period s each come back to within rounding.
  for (const double period : {0.01, 0.1, 0.25})
    for (const double burst : {period, 3 * period, 1.0, 7.5})
      for (const double e_good : {0.0, 0.05})
        for (const double e_bad : {0.6, 1.0})
          for (const double loss : {e_good, 0.1, 0.3, 0.55}) {
            if (burst < period || loss >= e_bad || loss < e_good) continue;
            const double pbg = period / burst;
            if (pbg * (loss - e_good) / (e_bad - loss) > 1) continue;
            INFO(period << " " << burst << " " << e_good << " " << e_bad << " " << loss);
            const BurstProbabilities p =
                burst_probabilities(loss, burst, period, e_good, e_bad, "t");
            CommsSpec m;
            m.loss = LossModel::gilbert_elliott;
            m.p_gb = p.p_gb, m.p_bg = p.p_bg, m.e_good = e_good, m.e_bad = e_bad;
            CHECK(m.mean_loss() == Approx(loss).epsilon(1e-13).margin(1e-15));
            CHECK(period / p.p_bg == Approx(burst).epsilon(1e-13));
          }
}

TEST_CASE("burst spelling: beacon 0 means a message every step of h", "[loss][burst]") {
  Experiment e = seconds_spelling(0.2, 0.5, 0);
  e.scenario.h_s = 0.01;
  resolve_burst_spelling(e, "t");
  CHECK(e.scenario.comms.p_bg == 0.02);  // 50 steps of 0.01 s
}

TEST_CASE("burst spelling: the simulated chain has that loss and bursts of that many seconds",
          "[loss][burst]") {
  // 0.25 loss in bursts of 0.6 s at a 0.1 s beacon: 6 messages a burst (p_bg = 1/6).
  Experiment e = seconds_spelling(0.25, 0.6, 0.1);
  resolve_burst_spelling(e, "t");
  const CommsSpec& c = e.scenario.comms;
  const test::Measured m = test::measure(c, 240, 2000, 200);  // (5/6)^200: no burst cut short
  CHECK(std::abs(m.rate - 0.25) < 4 * m.rate_se);             // 4 standard errors
  // e_bad = 1, e_good = 0: a loss burst is a Bad sojourn, geometric with mean 1/p_bg messages.
  const double burst_s = 0.1 * m.burst;
  const double sd_s = 0.1 * std::sqrt((1 - c.p_bg) / (c.p_bg * c.p_bg));
  CHECK(std::abs(burst_s - 0.6) < 4 * sd_s / std::sqrt(static_cast<double>(m.bursts)));
}

TEST_CASE("burst spelling: inputs that cannot be mapped are refused, naming the field",
          "[loss][burst]") {
  // A burst shorter than one message (the class: any B < period, 0 and negative included).
  for (const double b : {0.05, 0.0999, 0.0, -1.0})
    refused(seconds_spelling(0.2, b, 0.1), "comms.burst", "at least one message");
  refused(seconds_spelling(0.2, 0.005, 0), "comms.burst", "at least one message");  // h = 0.01
  // A mean loss outside [e_good, e_bad).
  for (const double l : {1.0, 1.5, -0.1})
    refused(seconds_spelling(l, 1, 0.1), "comms.mean_loss", "[0, 1)");
  Experiment e = seconds_spelling(0.02, 1, 0.1);
  e.scenario.comms.e_good = 0.05;
  refused(e, "comms.mean_loss", "[0.05, 1)");
  e = seconds_spelling(0.5, 1, 0.1);
  e.scenario.comms.e_bad = 0.4;
  refused(e, "comms.mean_loss", "[0, 0.4)");
  e.scenario.comms.e_good = 0.4;
  refused(e, "comms.mean_loss", "e_good < e_bad");
  // High loss with bursts of one message: p_gb would exceed 1.
  refused(seconds_spelling(0.9, 0.1, 0.1), "comms.mean_loss", "p_gb = 9 > 1");
  // One key alone, another loss model, or both spellings at once.
  e = seconds_spelling(0.2, 1, 0.1);
  e.scenario.comms.given_burst_s.reset();
  refused(e, "comms.mean_loss", "without comms.burst");  // named by the key given
  e = seconds_spelling(0.2, 1, 0.1);
  e.scenario.comms.given_mean_loss.reset();
  refused(e, "comms.burst", "without comms.mean_loss");
  e = seconds_spelling(0.2, 1, 0.1);
  e.scenario.comms.loss = LossModel::bernoulli;
  refused(e, "comms.mean_loss", "comms.loss is bernoulli");
  e = seconds_spelling(0.2, 1, 0.1);
  e.scenario.comms.p_gb = 0.025;
  refused(e, "comms.p_gb", "given twice");
  e = seconds_spelling(0.2, 1, 0.1);
  e.scenario.comms.p_bg = 0.5;
  refused(e, "comms.p_bg", "given twice");
  // Without the seconds spelling nothing changes.
  Experiment plain;
  plain.scenario.comms.loss = LossModel::gilbert_elliott;
  plain.scenario.comms.p_gb = 0.3;
  Experiment same = plain;
  resolve_burst_spelling(same, "t");
  CHECK(same.scenario.comms == plain.scenario.comms);
}
