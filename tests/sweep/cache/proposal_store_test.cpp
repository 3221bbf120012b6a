// The tuned cross-entropy proposal kept with its job in the block cache (issue 19): written once,
// read back by later blocks, resumed and extended runs and shard merges instead of tuning again;
// a file that is damaged or belongs to another job is not used.

#include "sweep/cache/proposal_store.h"

#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/pmf.h"
#include "kernel/cross_entropy.h"
#include "support/hostile_json.h"
#include "sweep/cache/block_file.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/shard_merge.h"
#include "sweep/plan/sweep_plan.h"
#include "sweep/run/sweep_runner.h"
#include "sweep/spec/sweep_spec.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

//! Two importance-sampled jobs (d = 2, 3) of a short 3-follower platoon, n samples at one D0.
json is_sweep(std::int64_t n) {
  json j = json::parse(R"({
    "name": "ce", "base": {"coordination": "cacc", "followers": 3, "T": 12, "h": 0.02, "D0": 8.25,
                           "sampling": {"method": "importance", "pilot_samples": 60,
                                        "pilot_rounds": 3}},
    "axes": [{"field": "d", "values": [2, 3]}], "seed": 7})");
  j["samples"] = n;
  return j;
}

SweepPlan plan_of(std::int64_t n) {
  return plan_sweep(sweep_from_json(is_sweep(n), "ce.json"));
}

SweepRunSummary run(std::int64_t n, const fs::path& results, std::vector<std::size_t> only = {}) {
  SweepRunOptions o;
  o.results_dir = results;
  o.threads = 2;
  o.only = std::move(only);
  return run_sweep(plan_of(n), o);
}

int pmf_count(const Scenario& s) {
  return static_cast<int>(Pmf(s.decel).values().size());
}

}  // namespace

TEST_CASE("proposal file: read back exactly, refused for another job, D0, size or an edit",
          "[sweep][cache][proposal]") {
  CrossEntropyResult r;
  r.table = {0.1, 0.2, 0.7, 1.0 / 3, 1.0 / 3, 1.0 / 3};
  r.levels = {-2.5, -0.75, 0};
  r.pilot_samples = 180;
  r.reached = true;
  const std::string text = proposal_to_text("00aa", 7.25, 2, 3, r);
  std::string why;
  const auto back = proposal_from_text(text, "00aa", 7.25, 2, 3, &why);
  REQUIRE(back);
  CHECK(back->table == r.table);  // bit for bit
  CHECK(back->levels == r.levels);
  CHECK(back->pilot_samples == 180);
  CHECK(back->reached);
  const auto refused = [&](const std::string& t, const std::string& unit, double D0, int n, int j) {
    std::string reason;
    CHECK_FALSE(proposal_from_text(t, unit, D0, n, j, &reason));
    return reason;
  };
  CHECK_THAT(refused(text, "00bb", 7.25, 2, 3), Catch::Contains("another job"));
  CHECK_THAT(refused(text, "00aa", 6.75, 2, 3), Catch::Contains("D0 = 7.25"));
  CHECK_THAT(refused(text, "00aa", 7.25, 3, 3), Catch::Contains("2 followers"));
  CHECK_THAT(refused(text, "00aa", 7.25, 2, 11), Catch::Contains("3 pmf values"));
  std::string edited = text;
  edited.replace(edited.find("0.7"), 3, "0.6");
  CHECK_THAT(refused(edited, "00aa", 7.25, 2, 3), Catch::Contains("checksum"));
  CHECK_THAT(refused(text.substr(0, text.size() / 2), "00aa", 7.25, 2, 3),
             Catch::Contains("damaged"));
  CHECK_THAT(refused("[1, 2]", "00aa", 7.25, 2, 3), Catch::Contains("not a JSON object"));
}

TEST_CASE("proposal file: a mixture's shares and components read back exactly",
          "[sweep][cache][proposal][modes]") {
  CrossEntropyResult r;
  r.table = {0.1, 0.2, 0.7, 1.0 / 3, 1.0 / 3, 1.0 / 3, 0.5, 0.25, 0.25, 0.6, 0.3, 0.1};
  r.shares = {0.75, 0.25};
  r.levels = {-1, 0};
  r.pilot_samples = 40;
  r.reached = true;
  const std::string text = proposal_to_text("00aa", 7.25, 2, 3, r);
  CHECK_THAT(text, Catch::Contains("\"shares\""));
  std::string why;
  const auto back = proposal_from_text(text, "00aa", 7.25, 2, 3, &why);
  REQUIRE(back);
  CHECK(back->table == r.table);
  CHECK(back->shares == r.shares);
  // A single proposal writes no shares: its file is the one it always was.
  CrossEntropyResult one = r;
  one.shares.clear();
  one.table.resize(6);
  CHECK_THAT(proposal_to_text("00aa", 7.25, 2, 3, one), !Catch::Contains("shares"));
  // Shares that do not match the table are refused.
  CrossEntropyResult bad = r;
  bad.shares = {0.5, 0.25, 0.25};
  std::string reason;
  CHECK_FALSE(
      proposal_from_text(proposal_to_text("00aa", 7.25, 2, 3, bad), "00aa", 7.25, 2, 3, &reason));
  CHECK_THAT(reason, Catch::Contains("3 x 2 x 3"));
}

TEST_CASE("proposal store: tuned once, then read by another store instead of tuned",
          "[sweep][cache][proposal]") {
  sweep_test::TempDir dir("proposal");
  const SweepPlan plan = plan_of(100);
  const SweepJob& job = plan.jobs.at(0);
  const Scenario& s = job.experiment.scenario;
  const Scenario want = tuned_scenario(s, 8.25, job.experiment.seed);
  REQUIRE(want.sampling.proposal == ProposalKind::table);

  ProposalStore first = ProposalStore::of_results(dir.path());
  const Scenario a = first.tuned(job.id, s, 8.25, job.experiment.seed);
  CHECK(first.tunings() == 1);
  CHECK(a.sampling.table == want.sampling.table);
  CHECK(a.sampling.pilot_samples_used == want.sampling.pilot_samples_used);
  CHECK(fs::is_regular_file(first.file(job.id, 8.25)));
  first.tuned(job.id, s, 8.25, job.experiment.seed);  // asked again: no second pilot
  CHECK(first.tunings() == 1);

  // Another process (a resumed run, an MPI worker) reads it.
  ProposalStore second = ProposalStore::of_results(dir.path());
  const Scenario b = second.tuned(job.id, s, 8.25, job.experiment.seed);
  CHECK(second.tunings() == 0);
  CHECK(b.sampling.table == want.sampling.table);
  CHECK(b.sampling.pilot_samples_used == want.sampling.pilot_samples_used);

  // A damaged file, or one of another job, is tuned again and written over.
  const fs::path f = first.file(job.id, 8.25);
  const std::string good = sweep_test::read_file(f);
  for (const std::string& bad :
       {good.substr(0, good.size() - 9),
        proposal_to_text(plan.jobs.at(1).id, 8.25, s.followers, pmf_count(s), {})}) {
    sweep_test::write_file(f, bad);
    ProposalStore third = ProposalStore::of_results(dir.path());
    CHECK(third.tuned(job.id, s, 8.25, job.experiment.seed).sampling.table == want.sampling.table);
    CHECK(third.tunings() == 1);
    CHECK(sweep_test::read_file(f) == good);
  }
  // Any other scenario passes through untouched, and nothing is written for it.
  Scenario crude = s;
  crude.sampling.method = SamplingMethod::crude;
  ProposalStore fourth = ProposalStore::of_results(dir.path());
  CHECK(fourth.tuned("ffff", crude, 8.25, 1).sampling.table == crude.sampling.table);
  CHECK(fourth.tunings() == 0);
  CHECK_FALSE(fs::exists(fourth.file("ffff", 8.25)));
}

TEST_CASE(
    "an extended, resumed or sharded importance sweep uses the stored proposal: the bits "
    "of one run",
    "[sweep][cache][proposal]") {
  sweep_test::TempDir dir("proposal");
  const fs::path whole = dir.path() / "whole";
  const SweepRunSummary one = run(1200, whole);  // three blocks, two jobs, in one run
  REQUIRE(one.records.size() == 2);
  const SweepPlan plan = plan_of(1200);
  const ProposalStore whole_store = ProposalStore::of_results(whole);
  for (const SweepJob& j : plan.jobs) CHECK(fs::is_regular_file(whole_store.file(j.id, 8.25)));

  SECTION("extended from 500 to 1200 samples: the same tallies") {
    const fs::path ext = dir.path() / "ext";
    run(500, ext);
    const SweepRunSummary more = run(1200, ext);
    for (std::size_t k = 0; k < 2; ++k) CHECK(more.records[k].tallies == one.records[k].tallies);
  }
  SECTION("another stored proposal is never mixed with blocks drawn from the first") {
    // Issue 36: a proposal.json edited with its checksum recomputed passes every check of the
    // file; the blocks drawn from the original record its fingerprint, so they are computed
    // again under the stored one: the tallies of a run from scratch with it, never a mixture.
    const fs::path ext = dir.path() / "swapped";
    run(500, ext);
    const SweepJob& j = plan.jobs.at(0);
    const Scenario& s = j.experiment.scenario;
    CrossEntropyResult other;  // a valid proposal, but not the one the pilot would find
    other.table.assign(static_cast<std::size_t>(s.followers * pmf_count(s)), 1.0);
    other.pilot_samples = 1;
    const ProposalStore store = ProposalStore::of_results(ext);
    store.store(j.id, 8.25, s.followers, pmf_count(s), other);
    const SweepRunSummary more = run(1200, ext);
    const fs::path fresh = dir.path() / "fresh";
    ProposalStore::of_results(fresh).store(j.id, 8.25, s.followers, pmf_count(s), other);
    const SweepRunSummary scratch = run(1200, fresh);
    CHECK(more.records[0].tallies == scratch.records[0].tallies);
    CHECK_FALSE(more.records[0].tallies == one.records[0].tallies);
    CHECK(more.records[0].blocks.reused == 0);  // block 0 was drawn from the first: again
    CHECK(more.records[1].tallies == one.records[1].tallies);
    CHECK(more.records[1].blocks.reused == 1);  // job 1's proposal did not change
    std::string why;
    const auto kept = store.find(j.id, 8.25, s.followers, pmf_count(s), &why);
    REQUIRE(kept);
    CHECK(kept->table == other.table);  // not tuned again over it
    // Every block of job 0 now records the stored proposal.
    const BlockStore blocks = BlockStore::of_results(ext);
    for (std::int64_t b = 0; b < 3; ++b) {
      const auto block = blocks.find(j.id, j.unit, 8.25, b, &why);
      REQUIRE(block);
      CHECK(block->proposal == proposal_fingerprint(other.table));
    }
  }
  SECTION("a stored proposal edited by hand is refused and tuned again: the same tallies") {
    const fs::path ext = dir.path() / "edited";
    run(500, ext);
    const fs::path f = ProposalStore::of_results(ext).file(plan.jobs.at(1).id, 8.25);
    std::string text = sweep_test::read_file(f);
    const auto at = text.find("\"table\":[") + 9;
    text[at] = text[at] == '9' ? '8' : static_cast<char>(text[at] + 1);
    sweep_test::write_file(f, text);
    const SweepRunSummary more = run(1200, ext);
    for (std::size_t k = 0; k < 2; ++k) CHECK(more.records[k].tallies == one.records[k].tallies);
    CHECK(sweep_test::read_file(f) ==
          sweep_test::read_file(whole_store.file(plan.jobs.at(1).id, 8.25)));
  }
  SECTION("two shards merged: the proposals travel with the blocks, the same tallies") {
    const fs::path s0 = dir.path() / "s0", s1 = dir.path() / "s1", into = dir.path() / "into";
    run(1200, s0, {0});
    run(1200, s1, {1});
    const ShardMergeResult merged =
        merge_shard_outputs(plan, {s0, s1}, ResultLayout{into, "ce"}, nullptr);
    REQUIRE(merged.missing.empty());
    for (std::size_t k = 0; k < 2; ++k)
      CHECK(merged.summary.records[k].tallies == one.records[k].tallies);
    const ProposalStore merged_store = ProposalStore::of_results(into);
    for (const SweepJob& j : plan.jobs)
      CHECK(sweep_test::read_file(merged_store.file(j.id, 8.25)) ==
            sweep_test::read_file(whole_store.file(j.id, 8.25)));
  }
}

TEST_CASE(
    "a hostile proposal.json, a folder or a FIFO in its place is refused as a damaged block "
    "is, and tuned again over it",
    "[sweep][cache][proposal][robust]") {
  // Issue 36: the proposal store parsed without the bound every other reader has (a deeply
  // nested file crashed the sweep, SIGSEGV), and a folder where the file belongs made every
  // rerun fail (the write could not land).
  sweep_test::TempDir dir("proposal-hostile");
  const SweepPlan plan = plan_of(100);
  const SweepJob& job = plan.jobs.at(0);
  const Scenario& s = job.experiment.scenario;
  ProposalStore first = ProposalStore::of_results(dir.path());
  first.tuned(job.id, s, 8.25, job.experiment.seed);
  const fs::path f = first.file(job.id, 8.25);
  const std::string good = sweep_test::read_file(f);
  const std::vector<std::string> hostile = {
      test::deep_array_json(200000), test::deep_object_json(200000),
      test::duplicate_key_json("table"), test::nul_byte_json(), test::invalid_utf8_json()};
  for (const std::string& text : hostile) {
    INFO(text.substr(0, 40));
    std::string why, block_why;
    CHECK_FALSE(proposal_from_text(text, job.id, 8.25, s.followers, pmf_count(s), &why));
    CHECK_FALSE(block_from_text(text, "b.json", &block_why));  // refused alike
    CHECK_FALSE(why.empty());
    sweep_test::write_file(f, text);
    ProposalStore again = ProposalStore::of_results(dir.path());
    again.tuned(job.id, s, 8.25, job.experiment.seed);
    CHECK(again.tunings() == 1);
    CHECK(sweep_test::read_file(f) == good);
  }
  // Not a regular file where proposal.json belongs: a folder (moved aside, as one where a block
  // belongs is), a FIFO (replaced); each rerun then reads the file written over it.
  for (const std::string kind : {"folder", "fifo"}) {
    INFO(kind);
    fs::remove(f);
    if (kind == "folder") {
      fs::create_directory(f);
      sweep_test::write_file(f / "inside.txt", "kept");
    } else {
      REQUIRE(::mkfifo(f.c_str(), 0644) == 0);
    }
    ProposalStore again = ProposalStore::of_results(dir.path());
    CHECK(again.tuned(job.id, s, 8.25, job.experiment.seed).sampling.table ==
          first.tuned(job.id, s, 8.25, job.experiment.seed).sampling.table);
    CHECK(again.tunings() == 1);
    CHECK(fs::is_regular_file(f));
    CHECK(sweep_test::read_file(f) == good);
    ProposalStore later = ProposalStore::of_results(dir.path());
    later.tuned(job.id, s, 8.25, job.experiment.seed);
    CHECK(later.tunings() == 0);
  }
  bool aside = false;
  for (const auto& e : fs::directory_iterator(f.parent_path()))
    if (e.path().filename().string().rfind("proposal.json.not-a-proposal-", 0) == 0)
      aside = fs::exists(e.path() / "inside.txt");
  CHECK(aside);
}
