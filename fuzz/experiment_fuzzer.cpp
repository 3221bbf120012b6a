//! libFuzzer target: the experiment JSON parser and the input validation (issue 4).
//!
//! Properties checked on every input:
//!  - bad input is reported only as a ValidationError (what `platoon run` turns into exit 2); any
//!    other exception escapes, aborts, and is a finding (it would be exit 1 or a crash);
//!  - no sanitizer report (ASan, UBSan) inside the parser, the adapters or the checks;
//!  - a valid experiment round-trips through its canonical JSON (the text sweep job ids hash) to
//!    the same canonical JSON, and the copy is valid too.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/experiment_json.h"
#include "model/validate.h"
#include "model/validation_error.h"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "experiment_fuzzer: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace platoon;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Experiment e;
  try {
    e = parse_experiment_text(text, "fuzz.json");
  } catch (const ValidationError&) {
    return 0;
  }
  try {
    validate(e, "fuzz.json");
  } catch (const ValidationError&) {
    return 0;
  }
  (void)warnings(e);
  // A valid experiment: its canonical text (what job ids hash) must read back to itself and stay
  // valid.
  const nlohmann::json canonical = experiment_to_json(e);
  const std::string canonical_text = canonical_experiment_text(e);
  Experiment back;
  try {
    back = parse_experiment_text(canonical_text, "canonical.json");
    validate(back, "canonical.json");
  } catch (const ValidationError& err) {
    fail("the canonical JSON of a valid experiment is not read back as valid",
         canonical_text + "\n" + err.what());
  }
  if (experiment_to_json(back) != canonical)
    fail("the canonical JSON does not round-trip",
         canonical_text + "\n" + experiment_to_json(back).dump());
  return 0;
}
