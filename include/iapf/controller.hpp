// The per-UAV control law: the paper's Eq. (27) (algorithm A4) and the baselines it is compared
// with in §5.2 (A1 traditional APF, A2 IAPF alone, A3 the algorithm of its ref. [27]).
//
// Distributed by construction: a Controller holds only what one UAV is configured with (its target,
// formation offset, expected velocity and its row of the adjacency matrix) and its step() sees only
// what that UAV has on board: its own state, the messages its graph neighbours sent, the UAVs it
// senses and the obstacles it senses. Configuration is validated once, in the constructor; step()
// is noexcept, allocates nothing and returns a finite, bounded acceleration for every input.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "iapf/consensus.hpp"
#include "iapf/fields/attractive.hpp"
#include "iapf/fields/classic_apf.hpp"
#include "iapf/fields/inter_uav.hpp"
#include "iapf/fields/repulsive.hpp"
#include "iapf/inbox.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/robust.hpp"
#include "iapf/types.hpp"
#include "iapf/validation.hpp"

namespace iapf {

/// The four algorithms of §5.2, and ours.
enum class Algorithm {
  classic_apf,     ///< A1: Eq. 6-10, no inter-UAV field, no consensus
  iapf,            ///< A2: the IAPF alone, Eq. 11-24 (u = gamma3 F_usi)
  ref27,           ///< A3: ref. [27] as §5.2 characterises it: IAPF + consensus, inter-UAV field
                   ///<     without communication weights (a_ij -> 1), and "the dynamic obstacles
                   ///<     are not considered in the repulsive potential field function": no
                   ///<     Eq. 16-17 term (nor its +inf shell) for a moving obstacle (v_o > 0)
  iapf_consensus,  ///< A4: Eq. 27, the proposed algorithm
  robust,          ///< ours, beyond the paper: prioritised, degree-normalised, bounded (robust.hpp)
  /// Ours, a variant of A3 (this project's earlier A3): as ref27, but moving obstacles are repelled
  /// like static ones at their current position (Eq. 18's second line, the speed ignored).
  ref27_static_repulsion,
};

/// A3 and its variant: the inter-UAV field without a_ij, Eq. 18 without v_o.
inline bool is_ref27(Algorithm a) noexcept {
  return a == Algorithm::ref27 || a == Algorithm::ref27_static_repulsion;
}

inline const char* to_string(Algorithm a) noexcept {
  switch (a) {
    case Algorithm::classic_apf:
      return "A1";
    case Algorithm::iapf:
      return "A2";
    case Algorithm::ref27:
      return "A3";
    case Algorithm::iapf_consensus:
      return "A4";
    case Algorithm::robust:
      return "robust";
    case Algorithm::ref27_static_repulsion:
      return "a3_static_repulsion";
  }
  return "?";
}

inline const char* describe(Algorithm a) noexcept {
  switch (a) {
    case Algorithm::classic_apf:
      return "traditional APF (Eq. 6-10)";
    case Algorithm::iapf:
      return "IAPF alone (Eq. 11-24)";
    case Algorithm::ref27:
      return "IAPF + consensus as ref. [27] (unweighted, moving obstacles not repelled)";
    case Algorithm::iapf_consensus:
      return "IAPF + consensus (Eq. 27)";
    case Algorithm::robust:
      return "prioritised IAPF + degree-normalised consensus, bounded (ours, beyond the paper)";
    case Algorithm::ref27_static_repulsion:
      return "A3 repelling moving obstacles like static ones (ours, a variant of A3)";
  }
  return "?";
}

/// Accepts "A1".."A4", the names classic_apf, iapf, ref27, iapf_consensus, and "robust" and
/// "a3_static_repulsion" (alias ref27_static_repulsion), ours.
inline bool parse_algorithm(const std::string& s, Algorithm& out) noexcept {
  const std::pair<const char*, Algorithm> names[] = {
      {"A1", Algorithm::classic_apf},    {"classic_apf", Algorithm::classic_apf},
      {"A2", Algorithm::iapf},           {"iapf", Algorithm::iapf},
      {"A3", Algorithm::ref27},          {"ref27", Algorithm::ref27},
      {"A4", Algorithm::iapf_consensus}, {"iapf_consensus", Algorithm::iapf_consensus},
      {"robust", Algorithm::robust},
      {"a3_static_repulsion", Algorithm::ref27_static_repulsion},
      {"ref27_static_repulsion", Algorithm::ref27_static_repulsion}};
  for (const auto& [name, a] : names)
    if (s == name) {
      out = a;
      return true;
    }
  return false;
}

/// Which point of an obstacle is x_op in Eq. 16-19.
enum class SurfacePointRule {
  closest_point,  ///< the closest surface point (what FCL computes; Eq. 17 is then an exact
                  ///< gradient)
  centre_line     ///< the paper's text: where the segment UAV -> geometric centre meets the surface
};

/// Parameters shared by every UAV of a formation. Lengths in metres, times in seconds. Defaults
/// read the paper literally where it gives a value (§5.1) and are marked "choice" where it does
/// not.
template <class S>
struct ControllerParams {
  Algorithm algorithm = Algorithm::iapf_consensus;
  ConsensusGains<S> gains;         ///< gamma_1, gamma_2, gamma_3 of Eq. 25-27
  AttractiveParams<S> attractive;  ///< Eq. 12-15 [m]
  RepulsiveParams<S> repulsive;    ///< Eq. 16-20 [m]
  InterUavParams<S> inter_uav;     ///< Eq. 21-24 [m]
  ClassicApfParams<S> classic;     ///< Eq. 6-9 for A1 [m]
  RobustParams<S> robust;          ///< the robust algorithm (ours; unused by A1-A4)
  FieldScales<S> scales;           ///< length/velocity units, exponent and force caps
  /// The closest point comes from the Controller's distance policy (ClosedFormDistance by
  /// default; FclDistance in iapf/fcl/distance.hpp); the centre line is always in closed form.
  SurfacePointRule surface_point = SurfacePointRule::closest_point;
  /// Weight of Eq. 22's repulsive branch for a sensed UAV j with a_ij = 0 (in N_bar_i(t) but not in
  /// N_i). Literal reading: 0, so such pairs (UAVs 2 and 3 of the diamond) never repel.
  S unlinked_weight = S(0);
  /// Reference distance replacing d_uij in that branch [m]; repulsion acts below it (choice).
  S unlinked_distance = S(10);
  /// k_v [1/s]: optional absolute damping -k_v (v - v'). Not in Eq. 27 (literal: 0). Eq. 27 damps
  /// only velocity differences, so without it a formation oscillates about its targets.
  S velocity_damping = S(0);
  /// [m/s^2] magnitude limit of the output u. The paper has none; a finite cap keeps the output
  /// bounded, and +infinity regions push with exactly this magnitude.
  S max_acceleration = S(1e6);
  /// [s] messages older than this are ignored (treated as lost). Assumption 2: no delay, so .inf.
  S message_timeout = std::numeric_limits<S>::infinity();
  /// [s] messages stamped later than the UAV's time by more than this are ignored (a sender's
  /// clock running ahead); 0: none may be. Ours, beyond the paper (inbox.hpp).
  S message_future_tolerance = S(0);
  /// Use a neighbour's state extrapolated to the UAV's time, x_j + v_j (t - stamp), in Eq. 25-26
  /// instead of the state as sent. Ours, beyond the paper: false keeps A3/A4 literal.
  bool extrapolate_messages = false;
};

/// The magnitude limit of the controller's output [m/s^2]: max_acceleration, and for the robust
/// algorithm also robust.max_acceleration.
template <class S>
S effective_max_acceleration(const ControllerParams<S>& p) noexcept {
  if (p.algorithm != Algorithm::robust) return p.max_acceleration;
  return p.robust.max_acceleration < p.max_acceleration ? p.robust.max_acceleration
                                                        : p.max_acceleration;
}

/// One communication link of UAV i: a_ij > 0 and the expected distance d_uij. (The simulator's
/// SparseGraph stores its rows as Links too, with `neighbour` the sender's 0-based index.)
template <class S>
struct Link {
  int neighbour = -1;          ///< id of UAV j
  S weight = S(0);             ///< a_ij > 0
  S expected_distance = S(0);  ///< d_uij [m]
};

/// What one UAV is configured with.
template <class S>
struct UavSetup {
  int id = 0;
  Vec3<S> target = Vec3<S>::Zero();             ///< x_t [m]
  Vec3<S> formation_offset = Vec3<S>::Zero();   ///< x'_ui of Eq. 26, 43 [m]
  Vec3<S> expected_velocity = Vec3<S>::Zero();  ///< v'_ui of Eq. 26 [m/s]
  std::vector<Link<S>> links;                   ///< its row of A (Eq. 42), non-zero entries only
};

/// Another UAV as sensed on board (N_bar_i(t) of Eq. 27). `id` is -1 when not identified.
/// A1-A4 use the position only; the robust algorithm also uses the velocity when it is known
/// (otherwise it treats the other UAV as hovering).
template <class S>
struct SensedUav {
  int id = -1;
  Vec3<S> position = Vec3<S>::Zero();
  Vec3<S> velocity = Vec3<S>::Zero();  ///< [m/s], meaningful when velocity_known
  bool velocity_known = false;
};

template <class S>
struct ControlInput {
  S time = S(0);
  AgentState<S> self;
  Span<const NeighbourMessage<S>> messages;
  Span<const SensedUav<S>> sensed_uavs;
  Span<const Obstacle<S>> obstacles;
};

/// The control input and its parts, for logging. Fields are in m/s^2 after gamma_3.
template <class S>
struct ControlOutput {
  Vec3<S> acceleration = Vec3<S>::Zero();  ///< u_ui of Eq. 27, saturated
  Vec3<S> consensus = Vec3<S>::Zero();     ///< u_ci of Eq. 25
  Vec3<S> attractive = Vec3<S>::Zero();    ///< gamma_3 F_uti
  Vec3<S> repulsive = Vec3<S>::Zero();     ///< gamma_3 sum_o F_uopi (finite terms)
  Vec3<S> inter_uav = Vec3<S>::Zero();     ///< gamma_3 sum_j F_uij (finite terms)
  bool barrier = false;  ///< a +infinity region (inside d_omin, or d_umin if enabled) was entered
  bool invalid_state = false;  ///< own state not finite: the command is zero
  /// No message of any neighbour was used (the UAV has links, and every message was lost, stale
  /// or rejected): the consensus term is zero and the UAV flies on its own fields (inbox.hpp).
  bool isolated = false;
  unsigned messages_used = 0;
  unsigned messages_ignored = 0;  ///< every message not used: the sum of the five counts below
  unsigned messages_unlinked = 0;   ///< from senders that are not communication neighbours
  unsigned messages_invalid = 0;    ///< a field not finite
  unsigned messages_stale = 0;      ///< older than message_timeout, or in.time not finite
  unsigned messages_future = 0;     ///< stamped after in.time + message_future_tolerance
  unsigned messages_duplicate = 0;  ///< a newer acceptable message of the same sender was used
};

/// One UAV's controller. `Distance` is the distance policy (see ClosedFormDistance): the core
/// needs Eigen alone; `Controller<S, FclDistance>` computes x_op through FCL.
template <class S, class Distance = ClosedFormDistance>
class Controller {
 public:
  /// Validates and keeps a copy of the configuration. Throws std::invalid_argument listing every
  /// problem (compiled with exceptions); without exceptions check ok() instead.
  Controller(const ControllerParams<S>& params, UavSetup<S> setup, Distance distance = Distance())
      : params_(params), setup_(std::move(setup)), distance_(distance) {
    issues_ = validate(params_, setup_);
    if (!issues_.empty()) {
#if defined(__cpp_exceptions)
      std::string what = "invalid controller configuration:";
      for (const auto& i : issues_) what += "\n  " + i.path + ": " + i.message;
      throw std::invalid_argument(what);
#endif
    }
    precompute();
  }

  bool ok() const noexcept { return issues_.empty(); }
  const ConfigIssues& issues() const noexcept { return issues_; }
  const ControllerParams<S>& params() const noexcept { return params_; }
  const UavSetup<S>& setup() const noexcept { return setup_; }
  const Distance& distance() const noexcept { return distance_; }

  /// Every problem in the configuration, each naming its key path.
  static ConfigIssues validate(const ControllerParams<S>& p, const UavSetup<S>& u,
                               const std::string& prefix = "controller",
                               const std::string& uav_prefix = "uav") {
    ConfigIssues out;
    detail::IssueCollector c(out);
    const std::string P = prefix + ".";
    c.positive(P + "gains.gamma1", p.gains.gamma1);
    c.positive(P + "gains.gamma2", p.gains.gamma2);
    c.positive(P + "gains.gamma3", p.gains.gamma3);
    c.positive(P + "attractive.switch_distance", p.attractive.switch_distance);
    c.positive(P + "repulsive.d_min", p.repulsive.d_min);
    c.positive(P + "repulsive.d_max", p.repulsive.d_max);
    if (p.repulsive.d_min > 0 && p.repulsive.d_max > 0 && !(p.repulsive.d_min < p.repulsive.d_max))
      c.add(P + "repulsive.d_max", "must be greater than repulsive.d_min (" +
                                       detail::format_value(p.repulsive.d_min) + "), got " +
                                       detail::format_value(p.repulsive.d_max));
    c.open_interval(P + "repulsive.q", p.repulsive.q, S(0), S(1));
    c.positive(P + "inter_uav.d_min", p.inter_uav.d_min);
    c.positive(P + "inter_uav.d_max", p.inter_uav.d_max);
    if (p.inter_uav.d_min > 0 && p.inter_uav.d_max > 0 && !(p.inter_uav.d_min < p.inter_uav.d_max))
      c.add(P + "inter_uav.d_max", "must be greater than inter_uav.d_min (" +
                                       detail::format_value(p.inter_uav.d_min) + "), got " +
                                       detail::format_value(p.inter_uav.d_max));
    c.positive(P + "classic.attractive_gain", p.classic.attractive_gain);
    c.positive(P + "classic.repulsive_gain", p.classic.repulsive_gain);
    c.positive(P + "classic.influence_distance", p.classic.influence_distance);
    c.positive(P + "scales.length_unit", p.scales.length_unit);
    c.positive(P + "scales.velocity_unit", p.scales.velocity_unit);
    // e^cap times a force must stay finite in float (max ~3.4e38 ~ e^88).
    if (!(p.scales.exponent_cap > S(0) && p.scales.exponent_cap <= S(60)))
      c.add(P + "scales.exponent_cap",
            "must be in (0, 60], got " + detail::format_value(p.scales.exponent_cap));
    c.positive(P + "scales.force_limit", p.scales.force_limit);
    c.non_negative(P + "unlinked_weight", p.unlinked_weight);
    c.positive(P + "unlinked_distance", p.unlinked_distance);
    c.non_negative(P + "velocity_damping", p.velocity_damping);
    c.positive(P + "max_acceleration", p.max_acceleration);
    c.positive_or_infinite(P + "message_timeout", p.message_timeout);
    c.non_negative(P + "message_future_tolerance", p.message_future_tolerance);
    if (p.algorithm == Algorithm::robust) {
      const std::string R = P + "robust.";
      const RobustParams<S>& r = p.robust;
      c.positive(R + "cruise_speed", r.cruise_speed);
      c.positive(R + "approach_gain", r.approach_gain);
      c.positive(R + "velocity_gain", r.velocity_gain);
      c.non_negative(R + "formation_gain", r.formation_gain);
      c.non_negative(R + "formation_speed", r.formation_speed);
      c.non_negative(R + "velocity_consensus_gain", r.velocity_consensus_gain);
      c.positive(R + "obstacle_margin", r.obstacle_margin);
      c.positive(R + "separation_distance", r.separation_distance);
      if (r.obstacle_margin > S(0) &&
          !(std::isfinite(r.obstacle_range) && r.obstacle_range > r.obstacle_margin))
        c.add(R + "obstacle_range", "must be finite and greater than robust.obstacle_margin (" +
                                        detail::format_value(r.obstacle_margin) + "), got " +
                                        detail::format_value(r.obstacle_range));
      if (r.separation_distance > S(0) &&
          !(std::isfinite(r.separation_range) && r.separation_range > r.separation_distance))
        c.add(R + "separation_range",
              "must be finite and greater than robust.separation_distance (" +
                  detail::format_value(r.separation_distance) + "), got " +
                  detail::format_value(r.separation_range));
      c.open_interval(R + "braking_fraction", r.braking_fraction, S(0), S(1));
      c.positive(R + "max_acceleration", r.max_acceleration);
      c.non_negative(R + "escape_gain", r.escape_gain);
      c.non_negative(R + "escape_memory_speed", r.escape_memory_speed);
      c.non_negative(R + "virtual_obstacle_radius", r.virtual_obstacle_radius);
      c.non_negative(R + "virtual_obstacle_lifetime", r.virtual_obstacle_lifetime);
      c.positive(R + "stuck_time", r.stuck_time);
    }

    const std::string U = uav_prefix + ".";
    c.finite_vector(U + "target", u.target);
    c.finite_vector(U + "formation_offset", u.formation_offset);
    c.finite_vector(U + "expected_velocity", u.expected_velocity);
    for (std::size_t k = 0; k < u.links.size(); ++k) {
      const auto& l = u.links[k];
      const std::string L = U + "links[" + std::to_string(k) + "].";
      if (l.neighbour == u.id) c.add(L + "neighbour", "a UAV cannot link to itself (a_ii = 0)");
      if (l.neighbour < 0) c.add(L + "neighbour", "must be a UAV id >= 0");
      for (std::size_t m = 0; m < k; ++m)
        if (u.links[m].neighbour == l.neighbour)
          c.add(L + "neighbour", "duplicate link to UAV " + std::to_string(l.neighbour));
      c.positive(L + "weight", l.weight);
      c.positive(L + "expected_distance", l.expected_distance);
    }
    return out;
  }

  /// The same, with the robust algorithm's memory between steps (EscapeMemory: virtual obstacles
  /// where the UAV was stuck). A1-A4 ignore `memory`.
  ControlOutput<S> step(const ControlInput<S>& in, EscapeMemory<S>& memory) const noexcept {
    if (!ok()) return ControlOutput<S>();
    if (params_.algorithm == Algorithm::robust) return step_robust(in, &memory);
    return step(in);
  }

  /// Eq. (27) for A4, and the baselines; total and allocation-free.
  ControlOutput<S> step(const ControlInput<S>& in) const noexcept {
    ControlOutput<S> out;
    if (!ok()) return out;  // unreachable with exceptions; a zero command otherwise
    const Algorithm alg = params_.algorithm;
    if (alg == Algorithm::robust) return step_robust(in, nullptr);
    const S inv_l = inv_length_unit_;
    if (!in.self.position.allFinite() || !in.self.velocity.allFinite()) {
      out.invalid_state = true;  // nothing sensible to act on: a zero command
      return out;
    }
    const AgentState<S>& self = in.self;
    const Vec3<S> xs = self.position * inv_l;
    const Vec3<S> ts = setup_.target * inv_l;
    const FieldScales<S>& sc = params_.scales;
    const S gamma3 = params_.gains.gamma3;

    // Everything of Eq. 13-20 that depends only on the UAV and its target (r = ||x - x_t||,
    // r^q, r^(q-1) n_t), computed once for the attractive field and all m obstacles.
    const bool classic = alg == Algorithm::classic_apf;
    RepulsiveTargetTerms<S> tt;
    if (!classic) tt = repulsive_target_terms(xs, ts, repulsive_);

    // Attractive field: Eq. 7 (A1) or Eq. 13 (A2-A4); e = x - x_t = -(x_t - x) exactly.
    Vec3<S> f_att =
        classic
            ? classic_attractive_force(xs, ts, classic_, sc).force
            : attractive_force(Vec3<S>(-tt.to_target), tt.to_target.norm(), attractive_, sc).force;

    // Repulsive fields: Eq. 9 (A1) or Eq. 17 (A2-A4), summed over o = 1..m (Eq. 27). For A2-A4
    // the obstacles in range are gathered in batches and evaluated together (repulsive_forces).
    ForceSum<S> rep;
    const S reach = classic ? params_.classic.influence_distance : params_.repulsive.d_max;
    const bool centre_line = params_.surface_point == SurfacePointRule::centre_line;
    ObstacleBatch<S, 16> batch;
    // A3 (ref. [27] as §5.2 describes it): "the dynamic obstacles are not considered in the
    // repulsive potential field function", so a moving obstacle (v_o > 0, Eq. 18's condition)
    // contributes nothing, not even its +infinity shell.
    const bool skip_moving = alg == Algorithm::ref27;
    for (const Obstacle<S>& o : in.obstacles) {
      if (!valid_obstacle(o)) continue;
      if (skip_moving && o.velocity.squaredNorm() > S(0)) continue;
      const SurfacePoint<S> sp = surface_point(o, self.position);
      if (!(sp.signed_distance <= reach)) continue;  // out of range (or NaN): no force
      // grad ||x - x_op|| (Eq. 9, 17): for the closest point (closed form or FCL) it is the
      // returned outward normal (x - x_op) / d; for the centre-line point it is the direction
      // x - x_op at fixed x_op (as the gains are held fixed), not the surface normal there.
      Vec3<S> grad = sp.normal;
      if (centre_line) {
        const Vec3<S> n_o = detail::unit_or_zero(Vec3<S>(xs - sp.point * inv_l));
        if (!n_o.isZero()) grad = n_o;
      }
      if (classic) {
        // Eq. 9 pushes along grad ||x - x_op||; its barrier (d <= 0) along the outward normal.
        const S d = sp.signed_distance * inv_l;
        const Vec3<S>& dir = d > detail::tiny_length<S>() ? grad : sp.normal;
        rep.add(classic_repulsive_force(d, dir, classic_, sc));
        continue;
      }
      // v_o = ||v||, Obstacle::speed(); static obstacles (v = 0) skip the square root.
      const S v2 = o.velocity.squaredNorm();
      batch.push(sp.signed_distance * inv_l, sp.normal, grad, o.geometric_centre() * inv_l,
                 v2 > S(0) ? std::sqrt(v2) * inv_velocity_unit_ : S(0));
      if (batch.full()) {
        repulsive_forces(tt, batch, repulsive_, sc, rep);
        batch.size = 0;
      }
    }
    if (batch.size > 0) repulsive_forces(tt, batch, repulsive_, sc, rep);
    // Inter-UAV field over the sensed set N_bar_i(t), weighted by a_ij (Eq. 21-24, 27). Linked
    // UAVs are gathered in batches and evaluated together (inter_uav_forces).
    ForceSum<S> uav;
    if (!classic) {
      PairBatch<S, 16> pairs;
      std::size_t hint = 0;
      for (const SensedUav<S>& s : in.sensed_uavs) {
        if (s.id == setup_.id || !(detail::finite_probe(s.position) == S(0))) continue;
        const Link<S>* link = find_link(s.id, hint);
        const Vec3<S> xj = s.position * inv_l;
        if (link) {
          // a_ij in Eq. 22, or 1 for A3 (ref. [27] has no communication weights).
          pairs.push(xs - xj, is_ref27(alg) ? S(1) : link->weight, link->expected_distance);
          if (pairs.full()) {
            inter_uav_forces(pairs, inter_uav_, sc, uav);
            pairs.size = 0;
          }
        } else {
          // Not a communication neighbour: only the repulsive branch, with its own weight and
          // reference distance (there is no expected distance to attract to).
          // d >= d_ref and d >= d_umin (nothing to add), decided on d^2 without the square root:
          // d = sqrt(d^2) is monotonic in d^2, so the exact threshold gives the same answer.
          if ((xs - xj).squaredNorm() >= unlinked_silent_squared_) continue;
          uav.add(inter_uav_force(xs, xj, params_.unlinked_weight, unlinked_distance_, inter_uav_,
                                  sc));
        }
      }
      if (pairs.size > 0) inter_uav_forces(pairs, inter_uav_, sc, uav);
    }
    const Vec3<S> f_rep = rep.finite;
    const Vec3<S> f_uav = uav.finite;
    const bool barrier = rep.any_barrier || uav.any_barrier;
    const Vec3<S> barrier_push = rep.barrier + uav.barrier;

    // Improved consensus protocol, Eq. 25-26 (A3, A4).
    Vec3<S> u_c = Vec3<S>::Zero();
    const FormationError<S> own =
        formation_error(self, setup_.formation_offset, setup_.expected_velocity);
    const bool use_consensus = is_ref27(alg) || alg == Algorithm::iapf_consensus;
    std::size_t hint = 0;
    for (std::size_t k = 0; k < in.messages.size(); ++k) {
      const NeighbourMessage<S>& m = in.messages[k];
      AgentState<S> sj;
      const Link<S>* link = accept_message(in, k, hint, out, sj);
      if (!link) continue;
      if (use_consensus)
        u_c += consensus_term(own, formation_error(sj, m.formation_offset, m.expected_velocity),
                              link->weight, params_.gains);
    }
    // No neighbour heard from: u_c = 0, and the fields alone steer (docs/model.md).
    out.isolated = !links_.empty() && out.messages_used == 0;

    // Eq. 27: u = u_c + gamma_3 (F_ut + sum F_uop + sum F_uij), plus the optional damping.
    out.consensus = u_c;
    out.attractive = gamma3 * f_att;
    out.repulsive = gamma3 * f_rep;
    out.inter_uav = gamma3 * f_uav;
    Vec3<S> u = u_c + out.attractive + out.repulsive + out.inter_uav -
                params_.velocity_damping * own.velocity;
    out.barrier = barrier;
    // +infinity dominates every finite term: inside a forbidden region only the barrier acts.
    if (barrier) {
      const Vec3<S> dir = detail::unit_or_zero(barrier_push);
      if (!dir.isZero()) u = params_.max_acceleration * dir;
    }
    out.acceleration = detail::saturate_fast(u, params_.max_acceleration);
    return out;
  }

 private:
  /// The robust algorithm (ours, docs/model.md "The robust algorithm"): a desired velocity built
  /// level by level, lowest priority first, each level constraining the ones below it, then
  /// tracked with a bounded acceleration.
  ///   4 goal        v = min(cruise, k_a |e|) e / |e|,  e = x_t - x
  ///   3 formation   + w_clear min(v_f, k_f |s|) s/|s|,  s = -sum_j w_ij (x_hat_i - x_hat_j),
  ///                 w_ij = a_ij / sum_j a_ij over the fresh links not blocked by an obstacle
  ///   2 separation  approach speed to each sensed UAV <= its braking speed (half the braking
  ///                 acceleration each: both UAVs brake)
  ///   1 obstacles   approach speed to each obstacle, relative to its velocity, <= its braking
  ///                 speed; what the obstacles block of the goal turns into an escape along them
  ///   u = sat_amax( k_v (v_des - v) - w_clear k_vc sum_j w_ij (v_hat_i - v_hat_j) )
  ControlOutput<S> step_robust(const ControlInput<S>& in, EscapeMemory<S>* memory) const noexcept {
    ControlOutput<S> out;
    if (!in.self.position.allFinite() || !in.self.velocity.allFinite()) {
      out.invalid_state = true;
      return out;
    }
    const RobustParams<S>& rp = params_.robust;
    const Vec3<S>& x = in.self.position;
    const Vec3<S>& v = in.self.velocity;
    const S a_max = effective_max_acceleration(params_);
    const S a_brake = rp.braking_fraction * a_max;
    const S tau = S(1) / rp.velocity_gain;  // reaction time of the velocity loop
    const S cruise = rp.cruise_speed;

    // Level 4, the goal: straight at the target, slowing down linearly over the last metres.
    const Vec3<S> to_target = setup_.target - x;
    const S dist = to_target.norm();
    const Vec3<S> goal_dir = detail::unit_or_zero(to_target, dist);
    const S goal_speed = std::min(cruise, rp.approach_gain * dist);
    const Vec3<S> v_goal = goal_speed * goal_dir;

    // The sensed obstacles in range, and the clearance that sets how much formation keeping may
    // act (none within the margin, fully beyond obstacle_range).
    S clearance = std::numeric_limits<S>::infinity();
    std::size_t nearest = in.obstacles.size();
    for (std::size_t k = 0; k < in.obstacles.size(); ++k) {
      const Obstacle<S>& o = in.obstacles[k];
      if (!valid_obstacle(o)) continue;
      const S d = distance_.closest(o, x).signed_distance;
      if (d < clearance) {
        clearance = d;
        nearest = k;
      }
    }
    const S w_clear = detail::smoothstep(clearance, rp.obstacle_margin, rp.obstacle_range);

    // Level 3, formation keeping: Eq. 25's two terms over the fresh links, normalised by the
    // links' total weight (so that the coupling does not grow with the degree), a link dropped
    // while an obstacle stands between the two UAVs (the formation deforms around it).
    const FormationError<S> own =
        formation_error(in.self, setup_.formation_offset, setup_.expected_velocity);
    Vec3<S> pos_sum = Vec3<S>::Zero(), vel_sum = Vec3<S>::Zero();
    S weight_sum = S(0);
    std::size_t hint = 0;
    for (std::size_t k = 0; k < in.messages.size(); ++k) {  // the inbox rules of A3/A4
      const NeighbourMessage<S>& m = in.messages[k];
      AgentState<S> sj;
      const Link<S>* link = accept_message(in, k, hint, out, sj);
      if (!link) continue;
      bool blocked = false;
      for (const Obstacle<S>& o : in.obstacles)
        if (valid_obstacle(o) && detail::segment_blocked(o, x, sj.position)) {
          blocked = true;
          break;
        }
      if (blocked) continue;
      const FormationError<S> other = formation_error(sj, m.formation_offset, m.expected_velocity);
      pos_sum += link->weight * (own.position - other.position);
      vel_sum += link->weight * (own.velocity - other.velocity);
      weight_sum += link->weight;
    }
    // No neighbour heard from: no formation term; the UAV flies on its goal and avoidance.
    out.isolated = !links_.empty() && out.messages_used == 0;
    Vec3<S> v_form = Vec3<S>::Zero(), u_vel = Vec3<S>::Zero();
    if (weight_sum > S(0)) {
      const Vec3<S> s = -pos_sum / weight_sum;
      const S sn = s.norm();
      v_form = detail::unit_or_zero(s, sn) * std::min(rp.formation_speed, rp.formation_gain * sn);
      u_vel = -rp.velocity_consensus_gain * (vel_sum / weight_sum);
    }
    Vec3<S> v_des = v_goal + w_clear * v_form;

    // The escape from local minima: what the obstacles would remove from the goal and formation
    // velocity (one pass, nearest last) becomes speed along them, before the separation and
    // obstacle levels (so that they constrain it like any lower level).
    const Vec3<S> v_before_obstacles = v_des;
    {
      Vec3<S> probe = v_des, blocked_normal = Vec3<S>::Zero();
      S blocked_speed = S(0);
      clip_obstacles(in.obstacles, nearest, x, a_brake, tau, 1, probe, &blocked_normal,
                     &blocked_speed, S(-1), memory, in.time);
      // Normals that cancel (a UAV midway in a gap between two obstacles): back out along -goal.
      Vec3<S> n = detail::unit_or_zero(blocked_normal);
      if (blocked_normal.norm() < S(0.05) * blocked_speed) n = -goal_dir;
      // Stuck (no 1 m of progress for stuck_time, the goal mostly blocked now): fill the pocket,
      // the sphere's surface through the UAV, on the blocked side.
      if (memory && in.time == in.time) {
        if (memory->mark_distance < S(0) || dist <= memory->mark_distance - S(1)) {
          memory->mark_distance = dist;
          memory->mark_time = in.time;
        } else if (in.time - memory->mark_time >= rp.stuck_time && goal_speed > S(0) &&
                   blocked_speed >= S(0.5) * goal_speed && !n.isZero()) {
          const int k = memory->next;
          memory->centre[k] = x - rp.virtual_obstacle_radius * n;
          memory->expires[k] = in.time + rp.virtual_obstacle_lifetime;
          memory->next = (k + 1) % EscapeMemory<S>::kMarks;
          memory->mark_time = in.time;  // the next one no sooner than stuck_time from now
        }
      }
      if (blocked_speed > S(0) && goal_speed > S(0) && !n.isZero()) {
        const S want = std::min(cruise, rp.escape_gain * std::min(blocked_speed, goal_speed));
        // Candidates in order of preference (detail::escape_direction), then the fixed turning
        // sense reversed; the first that the obstacles leave at least half of is taken. If none
        // is (a gap narrower than two margins, a corner), the freest one, backing out along n.
        const Vec3<S> first = detail::escape_direction(n, goal_dir, v, rp.escape_memory_speed);
        Vec3<S> sense = n.cross(Vec3<S>::UnitZ());
        if (sense.norm() < S(0.1)) sense = n.cross(Vec3<S>::UnitX());
        sense = detail::unit_or_zero(sense);
        const Vec3<S> candidates[3] = {first, sense, Vec3<S>(-sense)};
        Vec3<S> t = first;
        S best = -std::numeric_limits<S>::infinity();
        for (const Vec3<S>& c : candidates) {
          Vec3<S> trial = want * c;
          clip_obstacles(in.obstacles, nearest, x, a_brake, tau, 1, trial, nullptr, nullptr, S(-1),
                         memory, in.time);
          const S kept = trial.dot(c);
          if (kept > best) {
            best = kept;
            t = c;
          }
          if (kept >= S(0.5) * want) break;
        }
        if (best < S(0.5) * want) t = detail::unit_or_zero(Vec3<S>(t + n));
        const S along = probe.dot(t);  // what already moves along t counts
        v_des = probe + (along < want ? (want - along) : S(0)) * t;
      }
    }

    // Level 1, obstacles: three passes, so that a correction for one obstacle that pushes
    // towards another is corrected again, the nearest obstacle last in each pass: where the
    // constraints conflict (a gap narrower than two margins) the most urgent one holds.
    bool barrier =
        clip_obstacles(in.obstacles, nearest, x, a_brake, tau, 3, v_des, nullptr, nullptr, S(-1),
                       memory, in.time);

    // Level 2, separation from every sensed UAV within separation_range. It comes after the
    // obstacles so that two UAVs pressed together by obstacles (a pocket between three of them)
    // can part into the outer half of the obstacle margin; the last pass below keeps them out of
    // the inner half.
    Vec3<S> v_sep = Vec3<S>::Zero();
    for (const SensedUav<S>& o : in.sensed_uavs) {
      if (o.id == setup_.id || !(detail::finite_probe(o.position) == S(0))) continue;
      const Vec3<S> r = o.position - x;
      const S d = r.norm();
      if (!(d < rp.separation_range)) continue;
      // Coincident UAVs have no direction between them: a fixed one (up for the smaller id).
      const Vec3<S> towards = d > detail::tiny_length<S>()
                                  ? Vec3<S>(r / d)
                                  : Vec3<S>(S(o.id > setup_.id ? -1 : 1) * Vec3<S>::UnitZ());
      const Vec3<S> ref = o.velocity_known && detail::finite_probe(o.velocity) == S(0)
                              ? o.velocity
                              : Vec3<S>::Zero();
      const S allowed = detail::braking_speed(d - rp.separation_distance, S(0.5) * a_brake, tau);
      if (d < rp.separation_distance) barrier = true;
      const Vec3<S> before = v_des;
      detail::limit_approach(v_des, towards, ref, allowed);
      v_sep += v_des - before;
    }

    // Level 1 again, hard: the inner half of the obstacle margin, over everything.
    clip_obstacles(in.obstacles, nearest, x, a_brake, tau, 2, v_des, nullptr, nullptr,
                   S(0.5) * rp.obstacle_margin, memory, in.time);

    const S speed = v_des.norm();
    if (speed > cruise) v_des *= cruise / speed;

    Vec3<S> u = rp.velocity_gain * (v_des - v) + w_clear * u_vel;
    out.acceleration = detail::saturate_fast(u, a_max);
    out.consensus = w_clear * (u_vel + rp.velocity_gain * v_form);
    out.attractive = rp.velocity_gain * v_goal;
    out.repulsive = rp.velocity_gain * (v_des - v_before_obstacles);
    out.inter_uav = rp.velocity_gain * v_sep;
    out.barrier = barrier;
    return out;
  }

  /// Limits the approach speed of v to every obstacle in robust.obstacle_range to its braking
  /// speed, `passes` times over, the obstacle `nearest` last in each pass. Accumulates, over the
  /// first pass, the removed speed and the normals weighted by it. True when some obstacle is
  /// within robust.obstacle_margin.
  bool clip_obstacles(Span<const Obstacle<S>> obstacles, std::size_t nearest, const Vec3<S>& x,
                      S a_brake, S tau, int passes, Vec3<S>& v, Vec3<S>* blocked_normal,
                      S* blocked_speed, S margin = S(-1), const EscapeMemory<S>* memory = nullptr,
                      S time = S(0)) const noexcept {
    const RobustParams<S>& rp = params_.robust;
    if (margin < S(0)) margin = rp.obstacle_margin;
    const std::size_t m = obstacles.size();
    bool inside_margin = false;
    for (int pass = 0; pass < passes; ++pass) {
      // Virtual obstacles first (the real ones have the last word), soft: no inner margin.
      for (int k = 0; memory && k < EscapeMemory<S>::kMarks; ++k) {
        if (!(memory->expires[k] >= time)) continue;
        const Vec3<S> r = x - memory->centre[k];
        const S rn = r.norm();
        const Vec3<S> nrm = rn > detail::tiny_length<S>() ? Vec3<S>(r / rn) : Vec3<S>::UnitZ();
        const S d = rn - rp.virtual_obstacle_radius;
        if (!(d < rp.obstacle_range)) continue;
        const S allowed = detail::braking_speed(d, a_brake, tau);
        const S removed = detail::limit_approach(v, Vec3<S>(-nrm), Vec3<S>(Vec3<S>::Zero()),
                                                 allowed);
        if (pass == 0 && removed > S(0) && blocked_normal) {
          *blocked_normal += removed * nrm;
          *blocked_speed += removed;
        }
      }
      for (std::size_t q = 0; q <= m; ++q) {
        // q < m: every obstacle but the nearest, in input order; q == m: the nearest.
        const std::size_t k = q < m ? q : nearest;
        if (k >= m || (q < m && k == nearest)) continue;
        const Obstacle<S>& o = obstacles[k];
        if (!valid_obstacle(o)) continue;
        const SurfacePoint<S> sp = distance_.closest(o, x);
        if (!(sp.signed_distance < rp.obstacle_range)) continue;
        if (sp.signed_distance < margin) inside_margin = true;
        const S allowed = detail::braking_speed(sp.signed_distance - margin, a_brake, tau);
        const S removed = detail::limit_approach(v, Vec3<S>(-sp.normal), o.velocity, allowed);
        if (pass == 0 && removed > S(0) && blocked_normal) {
          *blocked_normal += removed * sp.normal;
          *blocked_speed += removed;
        }
      }
    }
    return inside_margin;
  }

  void precompute() {
    // Kernel parameters in the field's length unit (FieldScales::length_unit).
    const S l = params_.scales.length_unit;
    inv_length_unit_ = S(1) / l;
    inv_velocity_unit_ = S(1) / params_.scales.velocity_unit;
    attractive_ = params_.attractive;
    attractive_.switch_distance /= l;
    repulsive_ = params_.repulsive;
    repulsive_.d_min /= l;
    repulsive_.d_max /= l;
    if (is_ref27(params_.algorithm)) repulsive_.use_obstacle_speed = false;
    inter_uav_ = params_.inter_uav;
    inter_uav_.d_min /= l;
    inter_uav_.d_max /= l;
    classic_ = params_.classic;
    classic_.influence_distance /= l;
    unlinked_distance_ = params_.unlinked_distance * inv_length_unit_;
    unlinked_silent_squared_ = detail::smallest_square_with_root_at_least(
        std::max(unlinked_distance_, inter_uav_.d_min));
    // Links sorted by neighbour id (find_link() is a hint check, then a binary search), with
    // d_uij in the field's length unit.
    links_ = setup_.links;
    for (Link<S>& k : links_) k.expected_distance *= inv_length_unit_;
    std::sort(links_.begin(), links_.end(),
              [](const Link<S>& a, const Link<S>& b) { return a.neighbour < b.neighbour; });
  }

  /// Message k of the inbox through the inbox rules (inbox.hpp: one per sender, the newest;
  /// stale, future, unlinked and non-finite ones rejected), counted in `out`. Returns its link,
  /// with `state` the sender's state (extrapolated to in.time if so configured), or nullptr.
  const Link<S>* accept_message(const ControlInput<S>& in, std::size_t k, std::size_t& hint,
                                ControlOutput<S>& out, AgentState<S>& state) const noexcept {
    const NeighbourMessage<S>& m = in.messages[k];
    const Link<S>* link = find_link(m.sender, hint);
    const InboxRules<S> rules{params_.message_timeout, params_.message_future_tolerance};
    const MessageVerdict verdict = judge_message(in.messages, k, in.time, link != nullptr, rules);
    if (verdict != MessageVerdict::used) {
      ++out.messages_ignored;
      count_rejected(verdict, out);
      return nullptr;
    }
    ++out.messages_used;
    state = m.state;
    if (params_.extrapolate_messages) state.position += state.velocity * (in.time - m.stamp);
    return link;
  }

  /// The link to UAV `id`, or nullptr. `hint` is where the previous lookup ended: inputs in id
  /// order (the simulator's messages and sensed UAVs) hit it without searching.
  const Link<S>* find_link(int id, std::size_t& hint) const noexcept {
    const std::size_t n = links_.size();
    // Ids queried in increasing order (the simulator's sensed sets and inboxes): the answer is at
    // the hint, or id lies between the links before and at it and is not a neighbour at all.
    if (hint <= n && (hint == 0 || links_[hint - 1].neighbour < id)) {
      if (hint == n || links_[hint].neighbour > id) return nullptr;
      if (links_[hint].neighbour == id) return &links_[hint++];
    }
    std::size_t lo = 0, len = n;
    while (len > 0) {
      const std::size_t half = len / 2;
      if (links_[lo + half].neighbour < id) {
        lo += half + 1;
        len -= half + 1;
      } else {
        len = half;
      }
    }
    if (lo < n && links_[lo].neighbour == id) {
      hint = lo + 1;
      return &links_[lo];
    }
    return nullptr;
  }

  SurfacePoint<S> surface_point(const Obstacle<S>& o, const Vec3<S>& x) const noexcept {
    if (params_.surface_point == SurfacePointRule::centre_line)
      return centre_line_surface_point(o, x);
    return distance_.closest(o, x);
  }

  /// A sensed obstacle that is not a valid shape (non-finite, non-positive size) is ignored.
  /// Accepts exactly what iapf::validate(o) accepts (tested), without a branch per field and
  /// without building strings: the step cannot call validate().
  static bool valid_obstacle(const Obstacle<S>& o) noexcept {
    const S inf = std::numeric_limits<S>::infinity();
    const bool finite = detail::finite_probe(o.position) + detail::finite_probe(o.velocity) == S(0);
    const bool cylinder = o.shape == ObstacleShape::cylinder;
    const bool shape =
        cylinder || o.shape == ObstacleShape::sphere || o.shape == ObstacleShape::hemisphere;
    const bool radius = o.radius > S(0) && o.radius < inf;
    const bool height = !cylinder || (o.height > S(0) && o.height < inf);
    return finite & shape & radius & height;
  }

  static void count_rejected(MessageVerdict v, ControlOutput<S>& out) noexcept {
    switch (v) {
      case MessageVerdict::unlinked:
        ++out.messages_unlinked;
        break;
      case MessageVerdict::invalid:
        ++out.messages_invalid;
        break;
      case MessageVerdict::stale:
        ++out.messages_stale;
        break;
      case MessageVerdict::future:
        ++out.messages_future;
        break;
      case MessageVerdict::duplicate:
        ++out.messages_duplicate;
        break;
      case MessageVerdict::used:
        break;
    }
  }

  ControllerParams<S> params_;
  UavSetup<S> setup_;
  Distance distance_;
  ConfigIssues issues_;
  AttractiveParams<S> attractive_;
  RepulsiveParams<S> repulsive_;
  InterUavParams<S> inter_uav_;
  ClassicApfParams<S> classic_;
  S inv_length_unit_ = S(1);
  S inv_velocity_unit_ = S(1);
  S unlinked_distance_ = S(10);  ///< unlinked_distance / length_unit
  /// The smallest x with sqrt(x) >= max(unlinked_distance_, inter_uav_.d_min): an unlinked UAV at
  /// squared distance >= it adds nothing (Eq. 22's repulsive branch is zero beyond both).
  S unlinked_silent_squared_ = S(100);
  /// setup_.links sorted by neighbour id, expected_distance / length_unit
  std::vector<Link<S>> links_;
};

}  // namespace iapf
