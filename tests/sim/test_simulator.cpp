// Tests include/iapf/sim/simulator.hpp.
// The simulator at scale: the broadphase (grids, candidate lists) and the thread pool change
// how a step is computed, never what. Every claim here is an exact (bitwise) equality with the
// all-pairs, single-thread reference; a tolerance would hide a culled interaction. Also: the
// simulator feeds the metrics, and a graph given as edges runs as the same graph given densely.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iapf/all.hpp>
#include <limits>
#include <random>
#include <vector>

#include "support/bare_scenario.hpp"
#include "support/crowded_scenario.hpp"
#include "support/same_bits.hpp"

using namespace iapf;
using namespace iapf_test;

namespace {

/// Steps both simulators `steps` times and requires every state, control output and proximity
/// result to be the same bits at every step, then the same metrics at the end.
template <class S>
void require_identical_runs(Simulator<S>& a, Simulator<S>& b, int steps) {
  long interactions = 0;
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) {
      a.step();
      b.step();
    }
    REQUIRE(a.states().size() == b.states().size());
    for (std::size_t i = 0; i < a.states().size(); ++i) {
      INFO("step " << k << ", UAV " << i + 1);
      REQUIRE(same_bits(a.states()[i].position, b.states()[i].position));
      REQUIRE(same_bits(a.states()[i].velocity, b.states()[i].velocity));
      REQUIRE(same_bits(a.outputs()[i].acceleration, b.outputs()[i].acceleration));
      REQUIRE(a.outputs()[i].barrier == b.outputs()[i].barrier);
      interactions += a.outputs()[i].repulsive.isZero() ? 0 : 1;
      interactions += a.outputs()[i].inter_uav.isZero() ? 0 : 1;
    }
    const Proximity<S>& pa = a.proximity();
    const Proximity<S>& pb = b.proximity();
    INFO("step " << k);
    REQUIRE(same_bits(pa.separation.distance, pb.separation.distance));
    REQUIRE(pa.separation.uav_a == pb.separation.uav_a);
    REQUIRE(pa.separation.uav_b == pb.separation.uav_b);
    REQUIRE(same_bits(pa.clearance.distance, pb.clearance.distance));
    REQUIRE(pa.clearance.uav == pb.clearance.uav);
    REQUIRE(pa.clearance.obstacle == pb.clearance.obstacle);
    REQUIRE(pa.close_pairs == pb.close_pairs);
    REQUIRE(pa.inside_pairs == pb.inside_pairs);
    for (std::size_t o = 0; o < pa.obstacle_nearest.size(); ++o) {
      REQUIRE(same_bits(pa.obstacle_nearest[o].distance, pb.obstacle_nearest[o].distance));
      REQUIRE(pa.obstacle_nearest[o].index == pb.obstacle_nearest[o].index);
    }
  }
  CHECK(interactions > 0);  // the comparison covered active repulsive and inter-UAV fields
  const FormationMetrics<S>& ma = a.metrics();
  const FormationMetrics<S>& mb = b.metrics();
  CHECK(same_bits(ma.min_separation_seen().distance, mb.min_separation_seen().distance));
  CHECK(same_bits(ma.min_clearance_seen().distance, mb.min_clearance_seen().distance));
  CHECK(ma.uav_uav_collisions().count == mb.uav_uav_collisions().count);
  CHECK(ma.uav_obstacle_collisions().count == mb.uav_obstacle_collisions().count);
  CHECK(ma.last_obstacle_encounter() == mb.last_obstacle_encounter());
  for (std::size_t o = 0; o < ma.obstacle_count(); ++o) {
    CHECK(same_bits(ma.obstacle_clearance(o).distance, mb.obstacle_clearance(o).distance));
    CHECK(ma.obstacle_clearance(o).uav == mb.obstacle_clearance(o).uav);
  }
  CHECK(same_bits(a.statistics().min_separation_seen().distance,
                  b.statistics().min_separation_seen().distance));
}

/// What a run with candidate lists did, for the checks of each world.
struct ListRun {
  std::size_t builds = 0, overflows = 0;
};

/// Flies `sc` with the candidate lists (the default) and with the grids alone, and requires the
/// two runs to be the same bits at every step.
ListRun require_lists_change_no_bit(const Scenario<double>& sc, int steps) {
  SimulatorOptions grids_only;
  grids_only.candidate_lists = false;
  Simulator<double> reference(sc, grids_only);
  Simulator<double> listed(sc);
  REQUIRE(listed.uses_candidate_lists());
  REQUIRE_FALSE(reference.uses_candidate_lists());
  require_identical_runs(reference, listed, steps);
  return {listed.candidate_list_builds(), listed.candidate_list_overflows()};
}

}  // namespace

TEST_CASE("the broadphase changes no bit of a run: states, controls and metrics equal all-pairs",
          "[simulator][broadphase]") {
  for (Algorithm alg :
       {Algorithm::classic_apf, Algorithm::iapf, Algorithm::ref27, Algorithm::iapf_consensus,
        Algorithm::robust, Algorithm::ref27_static_repulsion}) {
    INFO("algorithm " << to_string(alg));
    const Scenario<double> sc = crowded(90, 60, 260, alg, 11);
    Simulator<double> reference(sc, {1, false});
    Simulator<double> culled(sc, {1, true});
    REQUIRE(culled.uses_broadphase());
    require_identical_runs(reference, culled, 120);
  }
}

TEST_CASE("a small scene is scanned in full by default, with the same bits as the grids",
          "[simulator][broadphase]") {
  // 20 UAVs and 20 obstacles: below SimulatorOptions::broadphase_min_bodies (64), where the
  // grids cost more than they save.
  const Scenario<double> sc = crowded(20, 20, 120, Algorithm::iapf_consensus, 15);
  Simulator<double> by_default(sc);
  CHECK_FALSE(by_default.uses_broadphase());
  SimulatorOptions forced;
  forced.broadphase_min_bodies = 0;
  Simulator<double> grids(sc, forced);
  REQUIRE(grids.uses_broadphase());
  require_identical_runs(by_default, grids, 150);
  SimulatorOptions at_threshold;
  at_threshold.broadphase_min_bodies = 40;  // n + m = 40: the grids again
  CHECK(Simulator<double>(sc, at_threshold).uses_broadphase());
}

TEST_CASE("candidate lists with a skin change no bit: built, reused, rebuilt as the swarm moves",
          "[simulator][broadphase][candidate_lists]") {
  for (Algorithm alg : {Algorithm::classic_apf, Algorithm::iapf_consensus, Algorithm::robust}) {
    INFO("algorithm " << to_string(alg));
    const ListRun run = require_lists_change_no_bit(crowded(120, 80, 260, alg, 16), 200);
    // Both paths of the lists ran: reuse (fewer builds than steps) and rebuilds as UAVs (10 m/s,
    // 0.5 m a step against a 6 m skin) and moving obstacles went their ways.
    CHECK(run.builds >= 3);
    CHECK(run.builds <= 100);
    CHECK(run.overflows == 0);
  }
}

TEST_CASE("each of the candidate lists' expiry rules is needed: crossing UAVs, fast obstacles",
          "[simulator][broadphase][candidate_lists]") {
  // The lists expire when two UAVs together may have crossed the UAV skin, or a UAV and an
  // obstacle the obstacle skin. In a swarm flying one way the first rule hides the second and
  // parallel flight hides both, so each gets a world where it alone decides.
  SECTION("the UAV skin: UAVs fly through each other, obstacles far in reach") {
    Scenario<double> sc = crowded(120, 80, 260, Algorithm::iapf_consensus, 16);
    // Each UAV flies to another's start (clear of every obstacle): the paths cross at random.
    for (std::size_t k = 0; k < sc.uavs.size(); ++k)
      sc.uavs[k].target = sc.uavs[(k + sc.uavs.size() / 2) % sc.uavs.size()].start.position;
    sc.controller.repulsive.d_max = 60;  // obstacle skin 15 m against a UAV skin of 6 m
    CHECK(require_lists_change_no_bit(sc, 200).builds >= 3);
  }
  SECTION("the obstacle skin: obstacles at 30 m/s past UAVs that crawl") {
    Scenario<double> sc = crowded(120, 80, 260, Algorithm::iapf_consensus, 16);
    sc.dynamics.max_speed = 0.5;  // 0.025 m a step: the UAV rule would wait 120 steps
    for (auto& t : sc.obstacles)
      if (t.moving) t.speed = 30;
    CHECK(require_lists_change_no_bit(sc, 200).builds >= 10);
  }
}

TEST_CASE("in float too, the grids, the candidate lists and the threads change no bit of a run",
          "[simulator][broadphase][candidate_lists][threads][float]") {
  for (Algorithm alg : {Algorithm::iapf_consensus, Algorithm::robust}) {
    INFO("algorithm " << to_string(alg));
    const Scenario<float> sc = crowded<float>(120, 80, 260, alg, 16);
    Simulator<float> reference(sc, {1, false});
    Simulator<float> listed(sc, {3, true});
    REQUIRE(listed.uses_candidate_lists());
    REQUIRE(listed.threads() == 3);
    require_identical_runs(reference, listed, 200);
    CHECK(listed.candidate_list_builds() >= 3);
    CHECK(listed.candidate_list_builds() <= 100);
    SimulatorOptions grids_only;
    grids_only.threads = 2;
    grids_only.candidate_lists = false;
    Simulator<float> again(sc, {1, false});
    Simulator<float> gridded(sc, grids_only);
    REQUIRE(gridded.uses_broadphase());
    REQUIRE_FALSE(gridded.uses_candidate_lists());
    require_identical_runs(again, gridded, 200);
  }
}

TEST_CASE("a candidate list that outgrows its room is served by the grids, with the same bits",
          "[simulator][broadphase][candidate_lists]") {
  // Every UAV flies to a target inside a ball of 40 m around the centre: the swarm contracts,
  // each UAV's list grows past twice its first size, and with no room left the UAV falls back
  // to the grid queries until the next build.
  Scenario<double> sc = crowded(150, 0, 260, Algorithm::iapf_consensus, 17);
  const Vec3<double> centre(130, 130, 130);
  for (UavSpec<double>& u : sc.uavs) u.target = centre + (u.start.position - centre) * (40.0 / 260);
  REQUIRE(validate(sc).empty());
  SimulatorOptions no_room;
  no_room.candidate_list_room = 0;
  Simulator<double> listed(sc, no_room);
  Simulator<double> reference(sc, {1, false});
  REQUIRE(listed.uses_candidate_lists());
  require_identical_runs(reference, listed, 400);
  CHECK(listed.candidate_list_overflows() > 0);
}

TEST_CASE("the broadphase stays exact for the paper's centre-line surface point and FCL distances",
          "[simulator][broadphase]") {
  Scenario<double> sc = crowded(60, 40, 220, Algorithm::iapf_consensus, 12);
  for (auto [rule, backend] :
       {std::pair{SurfacePointRule::centre_line, DistanceBackend::closed_form},
        std::pair{SurfacePointRule::closest_point, DistanceBackend::fcl}}) {
    sc.controller.surface_point = rule;
    sc.distance_backend = backend;
    Simulator<double> reference(sc, {1, false});
    Simulator<double> culled(sc, {1, true});
    REQUIRE(culled.uses_broadphase());
    require_identical_runs(reference, culled, 60);
  }
}

TEST_CASE("trajectories are bit-identical whatever the thread count", "[simulator][threads]") {
  const Scenario<double> sc = crowded(300, 120, 400, Algorithm::iapf_consensus, 13);
  Simulator<double> one(sc, {1, true});
  REQUIRE(one.threads() == 1);
  for (unsigned threads : {2u, 3u, 8u}) {
    INFO(threads << " threads");
    Simulator<double> many(sc, {threads, true});
    REQUIRE(many.threads() == threads);
    REQUIRE(many.uses_broadphase());
    Simulator<double> reference(sc, {1, true});
    require_identical_runs(reference, many, 80);
  }
  Simulator<double> all_pairs_threaded(sc, {4, false});
  require_identical_runs(one, all_pairs_threaded, 40);
}

namespace {

/// Requires sim.lyapunov() and the proximity overload of FormationMetrics::instant() to give the
/// same bits as the all-pairs FormationMetrics::lyapunov() and instant() at every step.
void require_sparse_metrics_equal(Simulator<double>& sim, int steps) {
  int repulsive_finite = 0, linked = 0;
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) sim.step();
    const Span<const AgentState<double>> st(sim.states().data(), sim.states().size());
    const Span<const Obstacle<double>> ob(sim.obstacles().data(), sim.obstacles().size());
    const FormationMetrics<double>& fm = sim.metrics();
    INFO("step " << k);
    const LyapunovTerms<double> dense = fm.lyapunov(st, ob);
    const LyapunovTerms<double> sparse = sim.lyapunov();
    REQUIRE(same_bits(dense.kinetic, sparse.kinetic));
    REQUIRE(same_bits(dense.consensus, sparse.consensus));
    REQUIRE(same_bits(dense.repulsive, sparse.repulsive));
    REQUIRE(same_bits(dense.inter_uav, sparse.inter_uav));
    if (dense.repulsive > 0 && std::isfinite(dense.repulsive)) ++repulsive_finite;
    if (dense.consensus > 0 && dense.inter_uav != 0) ++linked;
    const InstantMetrics<double> all = fm.instant(st, ob);
    const InstantMetrics<double> px = fm.instant(st, sim.proximity());
    REQUIRE(same_bits(all.max_formation_error, px.max_formation_error));
    REQUIRE(same_bits(all.max_velocity_error, px.max_velocity_error));
    REQUIRE(same_bits(all.separation.distance, px.separation.distance));
    REQUIRE(all.separation.uav_a == px.separation.uav_a);
    REQUIRE(all.separation.uav_b == px.separation.uav_b);
    REQUIRE(same_bits(all.clearance.distance, px.clearance.distance));
    REQUIRE(all.clearance.uav == px.clearance.uav);
    REQUIRE(all.clearance.obstacle == px.clearance.obstacle);
  }
  // The comparison covered obstacles within d_omax and active graph terms.
  CHECK(repulsive_finite > 0);
  CHECK(linked > 0);
}

}  // namespace

TEST_CASE("Simulator::lyapunov and instant(proximity) equal the all-pairs metrics bit for bit",
          "[simulator][metrics]") {
  SECTION("A4, crowded, broadphase") {
    Simulator<double> sim(crowded(90, 60, 260, Algorithm::iapf_consensus, 21),
                          SimulatorOptions{2, true});
    require_sparse_metrics_equal(sim, 120);
  }
  SECTION("classic APF with a shorter influence distance: V(t) still uses A4's d_omax") {
    Scenario<double> sc = crowded(60, 40, 220, Algorithm::classic_apf, 22);
    sc.controller.classic.influence_distance = 5;
    Simulator<double> sim(std::move(sc));
    require_sparse_metrics_equal(sim, 80);
  }
  SECTION("a directed graph with unequal weights") {
    Scenario<double> sc = crowded(50, 30, 200, Algorithm::iapf_consensus, 23);
    MatrixX<double> a = ring_adjacency(sc.size());
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index j = 0; j < a.cols(); ++j)
        if (a(i, j) > 0 && i < j) a(i, j) = 0.5 + 0.01 * double(i);
    set_adjacency(sc, a, false);
    Simulator<double> sim(std::move(sc));
    require_sparse_metrics_equal(sim, 60);
  }
  SECTION("without the broadphase: the all-pairs evaluation itself") {
    Simulator<double> sim(crowded(40, 30, 200, Algorithm::iapf_consensus, 24),
                          SimulatorOptions{1, false});
    require_sparse_metrics_equal(sim, 40);
  }
}

// ---- the graph as edges (Scenario::edges) ---------------------------------------------------

namespace {

/// Runs a scenario with its graph given as a dense matrix (converted as the loader does)
/// and as edges: the same set-up (every controller's links, bit for bit), the same graph in the
/// metrics, then bit-identical runs, metrics and V(t).
void require_same_as_dense(const Scenario<double>& base, const MatrixX<double>& adjacency,
                           bool undirected, unsigned seed, int steps,
                           const MatrixX<double>* d = nullptr) {
  Scenario<double> dense = base;
  set_adjacency(dense, adjacency, undirected, d);
  const Scenario<double> sparse = with_edges(base, adjacency, undirected, seed, d);
  REQUIRE_FALSE(sparse.edges.empty());
  // The matrix gives every entry a_ij > 0: an undirected link twice, once per direction.
  REQUIRE(dense.edges.size() == (undirected ? 2 : 1) * sparse.edges.size());
  REQUIRE(validate(dense).empty());
  REQUIRE(validate(sparse).empty());
  Simulator<double> a(dense), b(sparse);
  for (std::size_t k = 0; k < dense.size(); ++k) {
    const auto& la = a.controller(k).setup().links;
    const auto& lb = b.controller(k).setup().links;
    REQUIRE(la.size() == lb.size());
    REQUIRE_FALSE(la.empty());
    for (std::size_t l = 0; l < la.size(); ++l) {
      CHECK(la[l].neighbour == lb[l].neighbour);
      CHECK(same_bits(la[l].weight, lb[l].weight));
      CHECK(same_bits(la[l].expected_distance, lb[l].expected_distance));
    }
    // The one-UAV make_setup() gives the same links as the prepared link lists.
    const auto one = make_setup(sparse, k).links;
    REQUIRE(one.size() == lb.size());
    for (std::size_t l = 0; l < one.size(); ++l) {
      CHECK(one[l].neighbour == lb[l].neighbour);
      CHECK(same_bits(one[l].expected_distance, lb[l].expected_distance));
    }
  }
  const FormationMetrics<double>& ma = a.metrics();
  const FormationMetrics<double>& mb = b.metrics();
  REQUIRE(ma.edges() == mb.edges());
  REQUIRE_FALSE(ma.edges().empty());
  for (std::size_t i = 0; i < dense.size(); ++i)
    for (std::size_t j = 0; j < dense.size(); ++j) {
      const bool want = i != j && (adjacency(Eigen::Index(i), Eigen::Index(j)) > 0 ||
                                   adjacency(Eigen::Index(j), Eigen::Index(i)) > 0);
      REQUIRE(ma.linked(i, j) == want);
      REQUIRE(mb.linked(i, j) == want);
    }
  require_identical_runs(a, b, steps);
  const Span<const AgentState<double>> xa(a.states().data(), a.states().size());
  const Span<const AgentState<double>> xb(b.states().data(), b.states().size());
  const Span<const Obstacle<double>> oa(a.obstacles().data(), a.obstacles().size());
  for (int k = 0; k < 10; ++k) {
    a.step();
    b.step();
    CHECK(same_bits(ma.current().max_formation_error, mb.current().max_formation_error));
    CHECK(same_bits(ma.current().max_velocity_error, mb.current().max_velocity_error));
    const LyapunovTerms<double> va = a.lyapunov(), vb = b.lyapunov();
    CHECK(same_bits(va.consensus, vb.consensus));
    CHECK(same_bits(va.inter_uav, vb.inter_uav));
    CHECK(same_bits(va.total(), vb.total()));
    const LyapunovTerms<double> wa = ma.lyapunov(xa, oa), wb = mb.lyapunov(xb, oa);
    CHECK(same_bits(wa.consensus, wb.consensus));
    CHECK(same_bits(wa.inter_uav, wb.inter_uav));
    CHECK(same_bits(wa.total(), wb.total()));
    CHECK(wa.consensus > 0);
    for (const IndexPair& e : ma.edges()) {
      const PairMetrics<double> pa = ma.pair(e.first, e.second, xa);
      const PairMetrics<double> pb = mb.pair(e.first, e.second, xb);
      CHECK(pb.linked);
      CHECK(same_bits(pa.formation_error, pb.formation_error));
    }
  }
  CHECK(ma.formation_recovery().time == mb.formation_recovery().time);
  CHECK(ma.velocity_consensus_time() == mb.velocity_consensus_time());
}

}  // namespace

TEST_CASE("a graph given as edges sets up and simulates bit-identically to the dense matrix",
          "[simulator][graph]") {
  SECTION("undirected ring, expected distances from the offsets") {
    require_same_as_dense(crowded(90, 60, 260, Algorithm::iapf_consensus, 11), ring_adjacency(90),
                          true, 1, 60);
  }
  SECTION("directed, unequal weights, an expected-distance matrix") {
    Scenario<double> sc = crowded(60, 40, 220, Algorithm::iapf_consensus, 26);
    MatrixX<double> a = ring_adjacency(sc.size());
    const Eigen::Index n = a.rows();
    MatrixX<double> d = MatrixX<double>::Constant(n, n, 7.0);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) {
        // Links i +- 2 one way only now and then (i +- 1 keep both: a spanning tree remains).
        const bool two = (j - i + n) % n == 2 || (i - j + n) % n == 2;
        if (two && (i + 2 * j) % 5 == 0) a(i, j) = 0;
        if (a(i, j) > 0) a(i, j) = 0.5 + 0.01 * double(i + 2 * j);
        d(i, j) = 1.1 * (sc.uavs[std::size_t(i)].formation_offset -
                         sc.uavs[std::size_t(j)].formation_offset)
                            .norm() +
                  0.25;
      }
    REQUIRE_FALSE(a == a.transpose());  // not symmetric
    require_same_as_dense(sc, a, false, 2, 50, &d);
  }
}

TEST_CASE("with the metrics off, the per-UAV clearance search equals the all-pairs statistics",
          "[broadphase][simulator]") {
  // A crowded world with moving obstacles and UAVs that graze them.
  std::mt19937_64 g(12);
  std::uniform_real_distribution<double> u(0, 250);
  Scenario<double> sc;
  sc.controller.repulsive.d_min = 2;
  sc.controller.repulsive.d_max = 20;
  sc.controller.inter_uav.d_max = 60;
  sc.controller.velocity_damping = 0.5;
  sc.controller.scales.length_unit = 10;
  sc.dt = 0.05;
  sc.duration = 1e6;
  sc.stop.when_all_arrived = false;
  sc.metrics.enabled = false;
  for (int o = 0; o < 80; ++o) {
    ObstacleTrack<double> t;
    t.body.shape = static_cast<ObstacleShape>(o % 3);
    t.body.radius = 3 + o % 7;
    t.body.height = 120;
    t.body.position = {u(g), u(g), o % 3 == 0 ? u(g) : 0.0};
    if (o % 4 == 0) {
      t.moving = true;
      t.end = t.body.position + Vec3<double>(50, 30, 0);
      t.speed = 7;
    }
    sc.obstacles.push_back(t);
  }
  while (sc.uavs.size() < 120) {
    UavSpec<double> s;
    s.start.position = {u(g), u(g), 5 + u(g)};
    s.target = s.start.position + Vec3<double>(100, -60, 0);
    bool ok = true;
    for (const auto& other : sc.uavs)
      ok = ok && (other.start.position - s.start.position).norm() > 3;
    for (const auto& t : sc.obstacles)
      ok = ok && closest_surface_point(t.at(0), s.start.position).signed_distance > 3 &&
           (t.moving || closest_surface_point(t.body, s.target).signed_distance > 3);
    s.formation_offset = s.start.position;  // d_uij = the start distances
    if (ok) sc.uavs.push_back(s);
  }
  const std::size_t n = sc.uavs.size();
  for (std::size_t i = 0; i + 1 < n; ++i) sc.edges.push_back({i, i + 1, 1.0, std::nullopt});
  Simulator<double> reference(sc, {1, false});
  Simulator<double> culled(sc, {2, true});
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 150; ++k) {
    const Clearance<double>& a = reference.proximity().clearance;
    const Clearance<double>& b = culled.proximity().clearance;
    INFO("step " << k);
    REQUIRE(a.distance == b.distance);
    REQUIRE(a.uav == b.uav);
    REQUIRE(a.obstacle == b.obstacle);
    REQUIRE(reference.proximity().separation.distance == culled.proximity().separation.distance);
    closest = std::min(closest, a.distance);
    reference.step();
    culled.step();
  }
  CHECK(closest < 20);  // the search was exercised near obstacles, not only far from them
  CHECK(reference.statistics().min_clearance_seen().distance ==
        culled.statistics().min_clearance_seen().distance);
  CHECK(reference.statistics().min_clearance_seen().uav ==
        culled.statistics().min_clearance_seen().uav);
  CHECK(reference.statistics().min_clearance_time() == culled.statistics().min_clearance_time());
}

TEST_CASE("the simulator observes every step, and metrics.enabled = false turns that off",
          "[metrics]") {
  Scenario<double> sc;
  sc.uavs.resize(2);
  sc.uavs[0].start.position = {0, -10, 20};
  sc.uavs[1].start.position = {0, 10, 20};
  sc.uavs[0].formation_offset = {0, -10, 0};
  sc.uavs[1].formation_offset = {0, 10, 0};
  sc.uavs[0].target = {100, -10, 20};
  sc.uavs[1].target = {100, 10, 20};
  sc.edges = {{0, 1, 1.0, std::nullopt}};
  sc.obstacles.push_back(sphere<double>({50, 0, 20}, 4));
  sc.controller.attractive.switch_distance = 20;
  sc.controller.repulsive.d_min = 1;
  sc.controller.repulsive.d_max = 10;
  sc.controller.inter_uav.d_min = 2;
  sc.controller.inter_uav.d_max = 50;
  sc.controller.velocity_damping = 0.5;
  sc.dynamics.max_speed = 10;
  sc.duration = 40;
  sc.safety_distance = 2;
  sc.stop.arrival_tolerance = 2;

  Simulator<double> sim(sc);
  while (!sim.finished()) sim.step();
  const FormationMetrics<double>& fm = sim.metrics();
  CHECK(fm.observations() == sim.step_count() + 1);
  CHECK(fm.last_time() == sim.time());
  CHECK(fm.min_separation_seen().distance == sim.statistics().min_separation_seen().distance);
  CHECK(fm.min_separation_time() == sim.statistics().min_separation_time());
  CHECK(fm.min_clearance_seen().distance == sim.statistics().min_clearance_seen().distance);
  CHECK(fm.obstacle_clearance(0).distance == fm.min_clearance_seen().distance);
  CHECK(fm.last_obstacle_encounter().has_value());  // the sphere sits between the two paths
  CHECK(fm.uav_uav_collisions().count == 0);
  CHECK(fm.uav_obstacle_collisions().count == 0);

  sc.metrics.enabled = false;
  Simulator<double> off(sc);
  while (!off.finished()) off.step();
  CHECK(off.metrics().observations() == 0);
  CHECK(off.step_count() == sim.step_count());
  CHECK(off.statistics().min_separation_seen().distance ==
        sim.statistics().min_separation_seen().distance);
  CHECK(off.statistics().min_clearance_seen().distance ==
        sim.statistics().min_clearance_seen().distance);
}

namespace {

void require_same_between(const RunStatistics<double>::BetweenSteps& a,
                          const RunStatistics<double>::BetweenSteps& b) {
  REQUIRE(a.count == b.count);
  REQUIRE(a.first_time == b.first_time);
  REQUIRE(same_bits(a.deepest.distance, b.deepest.distance));
  REQUIRE(a.deepest.uav == b.deepest.uav);
  REQUIRE(a.deepest.other == b.deepest.other);
  REQUIRE(same_bits(a.deepest.time, b.deepest.time));
}

}  // namespace

TEST_CASE("contacts between samples: the same with the broadphase, any thread count, all pairs",
          "[simulator][swept]") {
  // A1 with 1 s steps at 10 m/s among 400 thin (1 m) obstacles, half the UAVs flying each way:
  // UAVs cross obstacles and pass each other between samples (issue 13, item 2), which the
  // sampled statistics cannot see.
  Scenario<double> sc = crowded(200, 400, 260, Algorithm::classic_apf, 14);
  sc.dt = 1;
  sc.controller.classic.influence_distance = 1;
  sc.safety_distance = 8;  // crowded() starts UAVs >= 8 m apart
  for (ObstacleTrack<double>& t : sc.obstacles) t.body.radius = 1;
  // Every other UAV flies the opposite way (where that target is clear of the obstacles).
  for (std::size_t k = 1; k < sc.uavs.size(); k += 2) {
    UavSpec<double>& u = sc.uavs[k];
    const Vec3<double> back = u.start.position - (u.target - u.start.position);
    bool clear = true;
    for (const ObstacleTrack<double>& t : sc.obstacles)
      clear = clear && (t.moving || closest_surface_point(t.body, back).signed_distance > 3);
    if (clear) u.target = back;
  }
  REQUIRE(validate(sc).empty());
  Simulator<double> reference(sc, {1, false});
  Simulator<double> culled(sc, {1, true});
  Simulator<double> threaded(sc, {3, true});
  // The independent count: every UAV's segment against every obstacle and every other UAV's
  // (the kernel's own cull at 1 m, looser than any the simulator applies: a contact needs the
  // boxes to overlap).
  std::size_t obstacle_contacts = 0, uav_contacts = 0;
  std::vector<AgentState<double>> before = reference.states();
  for (int k = 0; k < 60; ++k) {
    reference.step();
    culled.step();
    threaded.step();
    const std::vector<AgentState<double>>& after = reference.states();
    const double t0 = k * sc.dt, t1 = (k + 1) * sc.dt;
    for (std::size_t i = 0; i < after.size(); ++i) {
      for (const ObstacleTrack<double>& o : sc.obstacles) {
        const auto a = swept_clearance(o, t0, t1, before[i].position, after[i].position, 1.0);
        if (a && a->distance <= 0 && a->start > 0 && a->end > 0) ++obstacle_contacts;
      }
      for (std::size_t j = i + 1; j < after.size(); ++j) {
        const Approach<double> a =
            closest_approach(Vec3<double>(before[i].position - before[j].position),
                             Vec3<double>(after[i].position - after[j].position));
        const double s = sc.safety_distance;
        if (a.distance < s && a.start >= s && a.end >= s) ++uav_contacts;
      }
    }
    before = after;
  }
  const RunStatistics<double>& r = reference.statistics();
  CHECK(r.uav_obstacle_between().count == obstacle_contacts);
  CHECK(r.uav_uav_between().count == uav_contacts);
  CHECK(obstacle_contacts > 0);
  CHECK(uav_contacts > 0);
  CHECK(r.uav_obstacle_between().deepest.distance <= 0);
  CHECK(r.uav_uav_between().deepest.distance < sc.safety_distance);
  for (const Simulator<double>* s : {&culled, &threaded}) {
    require_same_between(r.uav_obstacle_between(), s->statistics().uav_obstacle_between());
    require_same_between(r.uav_uav_between(), s->statistics().uav_uav_between());
  }
}

TEST_CASE("a UAV whose position stops changing while it flies is flagged frozen", "[metrics]") {
  // At x = 1e7 m (the largest coordinate validate() accepts) a double's spacing is 1.9e-9 m:
  // 0.5 m/s x 1e-9 s (the smallest dt it accepts) rounds away every step, though each value is
  // in range. The run statistics must say so rather than report a UAV that simply stands.
  Scenario<double> sc;
  sc.uavs.resize(1);
  sc.uavs[0].start.position = {1e7, 0, 20};
  sc.uavs[0].start.velocity = {-0.5, 0, 0};
  sc.uavs[0].target = {1e7 - 1024, 0, 20};
  sc.dynamics.max_speed = 0.5;
  sc.dt = 1e-9;
  sc.duration = 1e-8;
  REQUIRE(validate(sc).empty());
  Simulator<double> far(sc);
  while (!far.finished()) far.step();
  REQUIRE(far.step_count() == 10);
  CHECK(far.statistics().frozen(0).frozen());
  CHECK(far.statistics().frozen(0).steps == 10);
  CHECK(far.statistics().frozen(0).first_time == Approx(1e-9));
  // Near the origin the same flight moves and is not frozen.
  sc.uavs[0].start.position = {0, 0, 20};
  sc.uavs[0].target = {-1024, 0, 20};
  Simulator<double> near(sc);
  while (!near.finished()) near.step();
  CHECK_FALSE(near.statistics().any_frozen());
}
