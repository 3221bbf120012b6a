//! libFuzzer target: the result-document reader (io/result_json.h), which reads job files back from
//! disk, where they may be truncated, damaged or written by another version (issue 4).
//!
//! Properties checked on every input:
//!  - a bad document is reported only by an exception derived from std::exception (the job store
//!    then treats the file as missing); anything else is a finding, as is any sanitizer report;
//!  - a document that reads back is written again (result_to_json) and reads back to the same
//!    experiment and bit-identical tallies.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "io/experiment_json.h"
#include "io/provenance.h"
#include "io/result_json.h"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "result_fuzzer: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace platoon;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return 0;
  RunResult r;
  try {
    r = result_from_json(doc, "fuzz.json");
  } catch (const std::exception&) {
    return 0;
  }
  RunInfo info;
  info.seed = r.experiment.seed;
  nlohmann::json again;
  try {
    again = result_to_json(r.experiment, r.tallies, info);
  } catch (const std::exception& e) {
    fail("a document that reads back cannot be written again", e.what());
  }
  RunResult back;
  try {
    back = result_from_json(again, "again.json");
  } catch (const std::exception& e) {
    fail("a rewritten document does not read back", std::string(e.what()) + "\n" + again.dump());
  }
  if (experiment_to_json(back.experiment) != experiment_to_json(r.experiment) ||
      !(back.tallies == r.tallies))
    fail("a rewritten document reads back differently", again.dump());
  return 0;
}
