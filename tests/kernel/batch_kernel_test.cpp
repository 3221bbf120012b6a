// The fast kernel against the scalar reference (the oracle), in every mode and on every ISA.
#include <string>

#include <catch2/catch.hpp>

#include "kernel/batch_kernel.h"
#include "kernel/reference.h"

using namespace platoon;

namespace {

struct Mode {
  std::string name;
  Scenario scenario;
};

std::vector<Mode> modes() {
  std::vector<Mode> out;
  for (int r = 0; r <= 3; ++r)
    for (int option = 0; option < 4; ++option) {
      Scenario s;
      s.coordination = r == 0 ? Coordination::none : Coordination::cacc;
      s.r = r == 0 ? 1 : r;
      s.d_m = 2;  // many collisions, so the flags and impact speeds are really exercised
      std::string name = "r=" + std::to_string(r);
      if (option == 1) s.options.integrator = Integrator::exact, name += " exact";
      if (option == 2) s.options.followers_stop_at_rest = true, name += " followers_stop_at_rest";
      if (option == 3) s.options.leader_lag = true, name += " leader_lag";
      out.push_back({name, s});
    }
  return out;
}

}  // namespace

TEST_CASE("kernel matches the reference sample by sample in every mode", "[kernel]") {
  const int samples = 2048, lanes = 64;
  for (const Mode& m : modes()) {
    const Pmf pmf(m.scenario.decel);
    for (double D0 : {5.25, 9.75}) {
      BatchKernel kernel(m.scenario, D0, 11, lanes);
      int collisions = 0;
      for (int first = 0; first < samples; first += lanes) {
        kernel.run(static_cast<std::uint64_t>(first), lanes);
        for (int j = 0; j < lanes; ++j) {
          const SampleOutcome ref = reference_sample(m.scenario, pmf, D0, 11, static_cast<std::uint64_t>(first + j));
          const SampleOutcome got = kernel.outcome(j);
          INFO(m.name << " D0 = " << D0 << " sample " << first + j);
          REQUIRE(got.collided == ref.collided);
          REQUIRE(got.collision_step == ref.collision_step);
          for (std::size_t l = 0; l < ref.rv_mps.size(); ++l) REQUIRE(std::abs(got.rv_mps[l] - ref.rv_mps[l]) <= 1e-9);
          collisions += ref.collisions();
        }
      }
      INFO(m.name << " D0 = " << D0);
      CHECK(collisions > 0);  // the comparison saw collisions, not only empty outcomes
    }
  }
}

TEST_CASE("every ISA's kernel gives the same bits", "[kernel][isa]") {
  const auto isas = available_kernel_isas();
  INFO("ISAs on this CPU: " << isas.size());
  for (const Mode& m : modes()) {
    std::vector<SampleOutcome> first_isa;
    for (const char* isa : isas) {
      force_kernel_isa(isa);
      BatchKernel kernel(m.scenario, 7.25, 3, 40);  // 40: not a multiple of the vector width
      kernel.run(100, 37);
      for (int j = 0; j < 37; ++j) {
        const SampleOutcome o = kernel.outcome(j);
        if (isa == isas.front()) {
          first_isa.push_back(o);
        } else {
          INFO(m.name << " isa " << isa << " lane " << j);
          REQUIRE(o.collided == first_isa[j].collided);
          REQUIRE(o.rv_mps == first_isa[j].rv_mps);  // bit for bit
          REQUIRE(o.collision_step == first_isa[j].collision_step);
        }
      }
    }
    force_kernel_isa("");
  }
  CHECK_THROWS(force_kernel_isa("neon"));
}

TEST_CASE("a partial batch leaves the lanes it uses unchanged", "[kernel]") {
  Scenario s;
  s.d_m = 2;
  BatchKernel full(s, 8.25, 5, 16), partial(s, 8.25, 5, 16);
  full.run(32, 16);
  partial.run(32, 5);
  for (int j = 0; j < 5; ++j) {
    CHECK(partial.outcome(j).collided == full.outcome(j).collided);
    CHECK(partial.outcome(j).rv_mps == full.outcome(j).rv_mps);
  }
  Tally t(s.followers);
  partial.add_to(t);
  CHECK(t.samples == 5);
}
