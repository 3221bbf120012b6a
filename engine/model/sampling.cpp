#include "model/sampling.h"

namespace platoon {

const char* sampling_method_name(SamplingMethod m) {
  return m == SamplingMethod::crude ? "crude" : "importance";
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

}  // namespace platoon
