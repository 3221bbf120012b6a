#pragma once
//! Which V2V messages are lost (docs/MODEL.md, "Losing messages"): per directed link (sender i - q
//! -> receiver i) and message m, a pure function of (seed, sample, link, message).
//!
//! Message m of a sender is its m-th beacon, sent at step m B (B = beacon_steps); messages sent
//! before t = 0 (m < 0) are never lost. Its draw is w = random_words(seed, sample, i,
//! Stream::loss, (q << kLossMessageBits) | m), vehicle = the receiver i, and gives two uniforms:
//! u = uniform01 of (w0, w1) and e = uniform01 of (w2, w3).
//!  - bernoulli: lost iff u < loss_p. One uniform per (link, message) compared with p, so a larger
//!    p loses a superset of the messages a smaller p loses (monotone coupling).
//!  - gilbert_elliott: the link's chain is in Bad at m = 0 iff u < p_gb / (p_gb + p_bg) (its
//!    stationary distribution; Good when p_gb + p_bg = 0, as CommsSpec::mean_loss assumes); at
//!    m >= 1 from Good it goes Bad iff u < p_gb, from Bad it goes Good iff u < p_bg; the message
//!    is lost iff e < e_bad (in Bad) or e < e_good (in Good). The chain uses u only and the loss
//!    e only, so given the chain the losses are monotone in e_bad and e_good. (They are not
//!    monotone in p_gb or p_bg: the chain's path changes with them.)
//! The kernel evaluates the same comparisons on the same uniforms, lane by lane.

#include <cassert>
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "model/comms.h"

namespace platoon {

//! The loss stream's index of message m (>= 0) on the link from i - q to i.
constexpr std::uint64_t loss_index(int q, std::int64_t message) {
  return (static_cast<std::uint64_t>(q) << kLossMessageBits) | static_cast<std::uint64_t>(message);
}

//! The two uniforms of one (link, message): u drives the chain (or the Bernoulli trial), e the
//! Gilbert-Elliott loss trial.
struct LossUniforms {
  double chain = 0;
  double loss = 0;
};

//! The uniforms of message m >= 0 on the link (receiver - q -> receiver).
inline LossUniforms loss_uniforms(std::uint64_t seed, std::uint64_t sample, int receiver, int q,
                                  std::int64_t message) {
  const auto w = random_words(seed, sample, static_cast<std::uint32_t>(receiver), Stream::loss,
                              loss_index(q, message));
  return {uniform01_of_words(w[0], w[1]), uniform01_of_words(w[2], w[3])};
}

//! The loss parameters of a channel, with the stationary probability of Bad precomputed.
struct LossParams {
  LossModel model = LossModel::none;
  double p = 0;  //!< bernoulli
  double p_gb = 0, p_bg = 1, e_good = 0, e_bad = 1;
  double stationary_bad = 0;  //!< p_gb / (p_gb + p_bg), 0 when both are 0

  static LossParams make(const CommsSpec& c) {
    LossParams l;
    l.model = c.loss;
    l.p = c.loss_p;
    l.p_gb = c.p_gb;
    l.p_bg = c.p_bg;
    l.e_good = c.e_good;
    l.e_bad = c.e_bad;
    l.stationary_bad = c.p_gb + c.p_bg > 0 ? c.p_gb / (c.p_gb + c.p_bg) : 0.0;
    return l;
  }
};

//! One link's loss process, message by message (the Gilbert-Elliott chain is its state).
class LinkLoss {
 public:
  explicit LinkLoss(const LossParams& p) : p_(p) {}

  //! Whether message m is lost, given its uniforms; messages m = 0, 1, 2, ... in order.
  bool lost(std::int64_t m, const LossUniforms& u) {
    assert(m == next_);
    ++next_;
    switch (p_.model) {
      case LossModel::none:
        return false;
      case LossModel::bernoulli:
        return u.chain < p_.p;
      case LossModel::gilbert_elliott:
        if (m == 0)
          bad_ = u.chain < p_.stationary_bad;
        else if (bad_)
          bad_ = !(u.chain < p_.p_bg);
        else
          bad_ = u.chain < p_.p_gb;
        return u.loss < (bad_ ? p_.e_bad : p_.e_good);
    }
    return false;
  }
  bool bad() const { return bad_; }  //!< the chain's state after the last message

 private:
  LossParams p_;
  bool bad_ = false;
  std::int64_t next_ = 0;
};

//! Messages 0 .. count - 1 of one link: [m] = lost (for tests and analysis).
inline std::vector<bool> loss_pattern(const CommsSpec& c, std::uint64_t seed, std::uint64_t sample,
                                      int receiver, int q, std::int64_t count) {
  LinkLoss link(LossParams::make(c));
  std::vector<bool> out;
  out.reserve(static_cast<std::size_t>(count > 0 ? count : 0));
  for (std::int64_t m = 0; m < count; ++m)
    out.push_back(link.lost(m, loss_uniforms(seed, sample, receiver, q, m)));
  return out;
}

}  // namespace platoon
