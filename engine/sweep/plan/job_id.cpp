#include "sweep/plan/job_id.h"

#include <fmt/format.h>

#include <cmath>

#include "core/version.h"
#include "io/experiment_json.h"
#include "model/validate.h"
#include "sweep/cache/cache_layout.h"

namespace platoon {

std::uint64_t fnv1a_64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex64(std::uint64_t x) {
  return fmt::format("{:016x}", x);
}

nlohmann::json without_negative_zeros(const nlohmann::json& j) {
  if (j.is_number_float()) {
    const double x = j.get<double>();
    return x == 0 ? nlohmann::json(0.0) : j;
  }
  if (j.is_array() || j.is_object()) {
    nlohmann::json out = j;
    for (auto it = out.begin(); it != out.end(); ++it) *it = without_negative_zeros(*it);
    return out;
  }
  return j;
}

std::string unit_identity_text(const Experiment& e) {
  // The noise model's version only where the job draws noise: every other job keeps its id.
  // Without the law (coordination none) the radar is not read, and its noise is written as none
  // (io/field_registry.h, unused_as): such a job draws none, whatever its sensors say.
  const std::string noise = e.scenario.sensors.noisy() && law_is_used(e.scenario)
                                ? fmt::format("noise_model_version={}\n", kNoiseModelVersion)
                                : std::string();
  return fmt::format("platoon-unit\nlayout_version={}\nmodel_version={}\n{}{}", kCacheLayoutVersion,
                     kModelVersion, noise, without_negative_zeros(unit_identity_json(e)).dump());
}

std::string unit_id(const Experiment& e) {
  return hex64(fnv1a_64(unit_identity_text(e)));
}

}  // namespace platoon
