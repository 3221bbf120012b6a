#include "model/sampling.h"

namespace platoon {

const char* sampling_method_name(SamplingMethod m) {
  switch (m) {
    case SamplingMethod::crude:
      return "crude";
    case SamplingMethod::importance:
      return "importance";
    case SamplingMethod::exact:
      return "exact";
  }
  return "?";
}

const char* proposal_kind_name(ProposalKind k) {
  switch (k) {
    case ProposalKind::cross_entropy:
      return "cross_entropy";
    case ProposalKind::tilt:
      return "tilt";
    case ProposalKind::table:
      return "table";
  }
  return "?";
}

const char* proposal_modes_name(ProposalModes m) {
  return m == ProposalModes::links ? "links" : "single";
}

}  // namespace platoon
