#include "sweep/job_id.h"

#include <fmt/format.h>

#include "core/version.h"
#include "io/experiment_json.h"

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

std::string job_identity_text(const Experiment& e) {
  return fmt::format("platoon-job\nschema_version={}\nmodel_version={}\n{}", kSchemaVersion,
                     kModelVersion, canonical_experiment_text(e));
}

std::string job_id(const Experiment& e) {
  return hex64(fnv1a_64(job_identity_text(e)));
}

}  // namespace platoon
