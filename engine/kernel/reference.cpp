// The scalar reference: Algorithm 1's inner loop for one sample, written to be read beside it.
// Deliberately plain (vectors, if/else, a Jacobi update into fresh arrays, a channel object that
// keeps every message); the batch kernel must agree with it (identical collisions, impact speeds
// to rounding), which tests/kernel/batch_kernel_test.cpp, informed_kernel_test.cpp and
// braking_kernel_test.cpp check.
#include "kernel/reference.h"

#include <algorithm>
#include <stdexcept>

#include "model/control_law.h"
#include "model/dynamics/stages.h"
#include "model/vehicle_dynamics.h"

namespace platoon {

SampleOutcome reference_sample(const Scenario& s, const Pmf& pmf, double D0, std::uint64_t seed,
                               std::uint64_t sample, const ReferenceHooks& hooks) {
  const FollowerDraw draw(s, pmf, seed);
  return reference_run(s, D0, draw.draw_all(sample), seed, sample, hooks);
}

SampleOutcome reference_platoon(const Scenario& s, double D0, const std::vector<double>& D_followers,
                                const StepObserver& observer) {
  std::vector<FollowerParams> f;
  std::vector<bool> listed(static_cast<std::size_t>(s.followers + 1),
                           s.vehicles.connected != Connectivity::list);
  for (int l : s.vehicles.connected_list)
    if (l >= 1 && l <= s.followers) listed[static_cast<std::size_t>(l)] = true;
  // Trucks by position keep their class here (there is no sample to draw a share from).
  std::vector<char> trucks(listed.size(), 0);
  if (s.trucks.members == TruckMembers::positions)
    for (int l : s.trucks.positions)
      if (l >= 1 && l <= s.followers) trucks[static_cast<std::size_t>(l)] = 1;
  const ActuatorStage::Params brakes = ActuatorStage::make(s);
  for (std::size_t l = 0; l < D_followers.size(); ++l) {
    const bool truck = l + 1 < trucks.size() && trucks[l + 1];
    FollowerParams p;
    p.max_decel_mps2 = D_followers[l];
    p.tau_s = truck ? s.trucks.tau_s : s.tau_s;
    p.connected = l + 1 < listed.size() && listed[l + 1];
    p.truck = truck;
    p.dead_steps = truck ? brakes.truck_dead_steps : brakes.dead_steps;
    f.push_back(p);
  }
  ReferenceHooks hooks;
  hooks.observer = observer;
  return reference_run(s, D0, f, 0, 0, hooks);
}

SampleOutcome reference_run(const Scenario& s, double D0,
                            const std::vector<FollowerParams>& followers, std::uint64_t seed,
                            std::uint64_t sample, const ReferenceHooks& hooks) {
  const int N = s.followers;
  const std::int64_t K = s.steps();
  const StepConstants c = StepConstants::make(s.h_s, s.tau_s);  // the leader's (leader_lag)
  const ModelOptions& o = s.options;
  const ControlLaw law{s.ka, s.kv, s.kp, s.d_m, s.hw_s};
  // How vehicles brake (model/dynamics/stages.h): the leader's profile, the override.
  const LeaderStage::Params leader = LeaderStage::make(s);
  const AebStage::Params aeb = AebStage::make(s);

  // Initial state: x_i = -i (d + hw v0), v_i = v0, a_i = 0; the leader brakes from step 0 at its
  // profile's first value (the paper: -D0).
  if (static_cast<int>(followers.size()) != N)
    throw std::invalid_argument("reference_run: one parameter set per follower");
  std::vector<double> x(N + 1), v(N + 1, s.v0_mps), a(N + 1, 0.0), D(N + 1, D0);
  std::vector<StepConstants> lag(N + 1, c);  // [i]: follower i's own tau_i
  std::vector<bool> connected(N + 1, true);  // the leader is always connected
  std::vector<ActuatorStage::Delay> delay;   // [i - 1]: follower i's dead time
  std::vector<std::int64_t> dead(N + 1, 0);  // [i]: follower i's dead time in steps
  std::vector<bool> triggered(N + 1, false);  // [i]: follower i's AEB has fired
  for (int i = 0; i <= N; ++i) x[i] = -i * (s.d_m + s.hw_s * s.v0_mps);
  double profile = LeaderStage::profile(leader, D0, 0, 0.0);  // p[0]
  if (!o.leader_lag) a[0] = s.v0_mps > 0 ? profile : 0.0;
  for (int l = 1; l <= N; ++l) {
    const FollowerParams& f = followers[l - 1];
    D[l] = f.max_decel_mps2;
    if (f.tau_s != s.tau_s) lag[l] = StepConstants::make(s.h_s, f.tau_s);
    connected[l] = f.connected;
    dead[l] = f.dead_steps;
    delay.emplace_back(f.dead_steps);
  }
  InformationChannel channel(s, connected, x, seed, sample, hooks.lost);

  std::vector<int> CS(N + 2, 0);  // CS[0] and CS[N + 1] stay 0: no vehicle there
  std::vector<double> RV(N + 1, 0.0);
  std::vector<std::int64_t> CT(N + 1, 0);
  std::vector<double> xn(N + 1), vn(N + 1), an(N + 1);

  for (std::int64_t k = 0; k < K; ++k) {
    if (s.coordination != Coordination::none) channel.exchange(k, x, v, a);
    const double next_profile = LeaderStage::profile(leader, D0, k + 1, profile);  // p[k + 1]
    for (int j = 0; j <= N; ++j) {
      if (CS[j] == 1 || CS[j + 1] == 1) {  // frozen by a collision at an earlier step
        xn[j] = x[j];
        vn[j] = 0.0;
        an[j] = 0.0;
      } else if (j == 0 && !o.leader_lag) {  // the leader: a = its profile until at rest
        direct_step(o.integrator, c, x[0], v[0], a[0], xn[0], vn[0]);
        vn[0] = std::max(0.0, vn[0]);
        an[0] = vn[0] > 0 ? next_profile : 0.0;
      } else if (j == 0) {  // leader_lag: the profile through the lag, at rest for good once stopped
        if (v[0] <= 0) {
          xn[0] = x[0];
          vn[0] = 0.0;
          an[0] = 0.0;
        } else {
          lag_step(o.integrator, c, x[0], v[0], a[0], profile, xn[0], vn[0], an[0]);
          if (vn[0] <= 0) {
            vn[0] = 0.0;
            an[0] = 0.0;
          }
        }
      } else {
        double ub;
        if (s.coordination == Coordination::none) {
          // Full braking from the end of the dead time on, no lag; the cruise before it.
          ub = ActuatorStage::uncoordinated(k >= dead[j], D[j]);
        } else {
          // The law reads what follower j knows (radar, messages), never the true state of others.
          double u = 0.0;
          for (int q = 1; q <= s.terms_for(j); ++q) {
            const MeasuredTerm t = channel.measure(k, j, q, x, v, a);
            if (hooks.measured) hooks.measured(k, j, q, t);
            u += ControlLaw::masked_term(law.ka, law.kv, law.kp, law.spacing_of(q),
                                         law.headway_of(q), v[j], t.gap_m, t.rel_speed_mps,
                                         t.a_pred_mps2, t.available, t.accel_available);
            // AEB reads the radar's gap and relative speed, the q = 1 term's (r >= 1).
            if (q == 1 && aeb.on() && !triggered[j])
              triggered[j] = AebStage::triggers(aeb.ttc_s, t.gap_m, t.rel_speed_mps);
          }
          ub = AebStage::command(triggered[j], saturate(u, D[j]), D[j]);
          ub = delay[j - 1].push(ub);  // the command the brakes act on: D_j steps ago
        }
        // At rest, the brakes hold it there: with the option, under a braking command; once AEB
        // has fired, for good.
        if ((o.followers_stop_at_rest && v[j] <= 0 && ub <= 0) || (triggered[j] && v[j] <= 0)) {
          xn[j] = x[j];
          vn[j] = 0.0;
          an[j] = 0.0;
          continue;
        }
        if (s.coordination == Coordination::none) {
          direct_step(o.integrator, c, x[j], v[j], ub, xn[j], vn[j]);
          an[j] = ub;
        } else {
          lag_step(o.integrator, lag[j], x[j], v[j], a[j], ub, xn[j], vn[j], an[j]);
        }
        if ((o.followers_stop_at_rest || triggered[j]) && vn[j] < 0) {  // would cross zero: stops
          vn[j] = 0.0;
          an[j] = 0.0;
        }
      }
    }
    profile = next_profile;
    x.swap(xn);
    v.swap(vn);
    a.swap(an);
    // Collisions after the step: follower l reaches its predecessor's position.
    for (int l = 1; l <= N; ++l) {
      if (CS[l] == 0 && x[l] >= x[l - 1]) {
        CS[l] = 1;
        RV[l] = v[l] - v[l - 1];
        CT[l] = k + 1;
      }
    }
    if (hooks.observer) hooks.observer(k + 1, x, v, a);
  }

  SampleOutcome out;
  out.collided.assign(CS.begin() + 1, CS.begin() + 1 + N);
  out.rv_mps.assign(RV.begin() + 1, RV.end());
  out.collision_step.assign(CT.begin() + 1, CT.end());
  return out;
}

}  // namespace platoon
