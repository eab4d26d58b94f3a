// The simulator at scale: the broadphase (grid + bounding-volume trees) and the thread pool change
// how a step is computed, never what. Every claim here is an exact (bitwise) equality with the
// all-pairs, single-thread reference; a tolerance would hide a culled interaction.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <iapf/all.hpp>
#include <limits>
#include <random>
#include <vector>

using namespace iapf;

namespace {

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool same_bits(const Vec3<double>& a, const Vec3<double>& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

/// The ring graph i +- 1, i +- 2 of n UAVs as a dense adjacency matrix (unit weights).
MatrixX<double> ring_adjacency(std::size_t n) {
  const auto ni = static_cast<Eigen::Index>(n);
  MatrixX<double> a = MatrixX<double>::Zero(ni, ni);
  for (Eigen::Index i = 0; i < ni; ++i)
    for (Eigen::Index s : {1, 2}) {
      const Eigen::Index j = (i + s) % ni;
      if (j != i) a(i, j) = a(j, i) = 1;
    }
  return a;
}

/// Gives the scenario a graph as the YAML loader converts graph.adjacency (and a matrix
/// graph.expected_distance): the matrix checked, then every a_ij > 0 as a directed edge.
void set_adjacency(Scenario<double>& sc, const MatrixX<double>& a, bool undirected,
                   const MatrixX<double>* d = nullptr) {
  REQUIRE(validate_adjacency(a, undirected).empty());
  sc.edges = edges_from_adjacency(a, d);
  sc.undirected = false;
}

/// A crowded world: n UAVs and m obstacles in a cube of side `side`, so that most UAVs sense
/// others and many fly through obstacle fields; a ring graph i +- 1, i +- 2 (ring_adjacency(),
/// undirected); one obstacle in four moving. Seeded: the same scenario on every run.
Scenario<double> crowded(std::size_t n, std::size_t m, double side, Algorithm algorithm,
                         unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0, side);
  Scenario<double> sc;
  sc.controller.algorithm = algorithm;
  sc.controller.repulsive.d_min = 2;
  sc.controller.repulsive.d_max = 20;
  sc.controller.classic.influence_distance = 20;
  sc.controller.inter_uav.d_min = 3;
  sc.controller.inter_uav.d_max = 60;
  sc.controller.inter_uav.inner_region = InnerRegion::barrier;
  sc.controller.inter_uav.attraction = InterUavAttraction::deviation;
  sc.controller.unlinked_weight = 1;
  sc.controller.velocity_damping = 0.5;
  sc.controller.scales.length_unit = 10;
  sc.dynamics.max_speed = 10;
  sc.dt = 0.05;
  sc.duration = 1e6;
  sc.safety_distance = 4;  // some pairs come closer: collision episodes get exercised
  sc.stop.when_all_arrived = false;
  for (std::size_t o = 0; o < m; ++o) {
    ObstacleTrack<double> t;
    t.body.shape = static_cast<ObstacleShape>(o % 3);
    t.body.radius = 4 + 4 * static_cast<double>(o % 4);
    t.body.height = side / 2;
    t.body.position = {u(g), u(g), t.body.shape == ObstacleShape::sphere ? u(g) : 0.0};
    if (o % 4 == 0) {
      t.moving = true;
      t.end = t.body.position + Vec3<double>(60, -40, 10);
      t.speed = 6;
    }
    sc.obstacles.push_back(t);
  }
  while (sc.uavs.size() < n) {
    UavSpec<double> s;
    s.start.position = {u(g), u(g), 5 + u(g)};
    s.start.velocity = {1, 0.5, 0};
    s.target = s.start.position + Vec3<double>(-150, 80, 0);
    bool ok = true;
    for (const auto& other : sc.uavs)
      ok = ok && (other.start.position - s.start.position).norm() >= 2 * sc.safety_distance;
    for (const auto& t : sc.obstacles)
      ok = ok && closest_surface_point(t.at(0), s.start.position).signed_distance > 3 &&
           (t.moving || closest_surface_point(t.body, s.target).signed_distance > 3);
    if (!ok) continue;
    s.formation_offset = s.start.position;
    sc.uavs.push_back(s);
  }
  set_adjacency(sc, ring_adjacency(n), true);
  return sc;
}

/// Steps both simulators `steps` times and requires every state, control output and proximity
/// result to be the same bits at every step, then the same metrics at the end.
void require_identical_runs(Simulator<double>& a, Simulator<double>& b, int steps) {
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
    const Proximity<double>& pa = a.proximity();
    const Proximity<double>& pb = b.proximity();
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
  const FormationMetrics<double>& ma = a.metrics();
  const FormationMetrics<double>& mb = b.metrics();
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

}  // namespace

TEST_CASE("the broadphase changes no bit of a run: states, controls and metrics equal all-pairs",
          "[simulator][broadphase]") {
  for (Algorithm alg :
       {Algorithm::classic_apf, Algorithm::iapf, Algorithm::ref27, Algorithm::iapf_consensus}) {
    INFO("algorithm " << to_string(alg));
    const Scenario<double> sc = crowded(90, 60, 260, alg, 11);
    Simulator<double> reference(sc, {1, false});
    Simulator<double> culled(sc, {1, true});
    require_identical_runs(reference, culled, 120);
  }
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
    Simulator<double> reference(sc, {1, true});
    require_identical_runs(reference, many, 80);
  }
  Simulator<double> all_pairs_threaded(sc, {4, false});
  require_identical_runs(one, all_pairs_threaded, 40);
}

TEST_CASE("broadphase proximity equals the all-pairs scan, with ties, coincident, far and NaN UAVs",
          "[broadphase]") {
  std::mt19937_64 g(21);
  std::uniform_real_distribution<double> u(-200, 200);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 1 + static_cast<std::size_t>(trial * 7 % 97);
    std::vector<AgentState<double>> states(n);
    for (auto& s : states) s.position = {u(g), u(g), u(g)};
    // On a coarse lattice, so that equal distances (ties) are common.
    if (trial % 3 == 0)
      for (auto& s : states) s.position = (s.position / 25).array().round().matrix() * 25;
    if (n > 3) states[1].position = states[2].position;  // coincident pair
    if (n > 5) states[4].position = {1e7, -3e6, 2e5};    // a far outlier
    if (n > 7) states[6].position.x() = std::numeric_limits<double>::quiet_NaN();
    std::vector<Obstacle<double>> obstacles(static_cast<std::size_t>(trial % 11));
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      obstacles[o].shape = static_cast<ObstacleShape>(o % 3);
      obstacles[o].position = {u(g), u(g), o % 3 == 0 ? u(g) : -100.0};
      obstacles[o].radius = 5 + 30 * static_cast<double>(o % 4);
      obstacles[o].height = 150;
    }
    const Span<const AgentState<double>> st(states.data(), n);
    const Span<const Obstacle<double>> ob(obstacles.data(), obstacles.size());
    const double safety = 30;

    Proximity<double> ref;
    all_pairs_proximity(st, ob, safety, ref);

    Broadphase<double> bp;
    bp.reset(n, ob, std::vector<char>(obstacles.size(), 0));
    bp.update_uavs(st, 40 + 20 * (trial % 4));
    Proximity<double> px;
    px.uav_nearest.resize(n);
    px.obstacle_nearest.resize(obstacles.size());
    for (std::size_t i = 0; i < n; ++i)
      px.uav_nearest[i] = bp.nearest_uav(st, i, safety, px.close_pairs);
    for (std::size_t o = 0; o < obstacles.size(); ++o)
      px.obstacle_nearest[o] =
          bp.nearest_uav(obstacles[o], static_cast<std::uint32_t>(o), px.inside_pairs);
    detail::reduce_proximity(px);

    INFO("trial " << trial << ", n " << n);
    for (std::size_t i = 0; i < n; ++i) {
      INFO("UAV " << i);
      CHECK(same_bits(px.uav_nearest[i].distance, ref.uav_nearest[i].distance));
      CHECK(px.uav_nearest[i].index == ref.uav_nearest[i].index);
    }
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      CHECK(same_bits(px.obstacle_nearest[o].distance, ref.obstacle_nearest[o].distance));
      CHECK(px.obstacle_nearest[o].index == ref.obstacle_nearest[o].index);
    }
    CHECK(px.close_pairs == ref.close_pairs);
    CHECK(px.inside_pairs == ref.inside_pairs);
    CHECK(px.separation.uav_a == ref.separation.uav_a);
    CHECK(px.separation.uav_b == ref.separation.uav_b);
    CHECK(px.clearance.uav == ref.clearance.uav);
    CHECK(px.clearance.obstacle == ref.clearance.obstacle);
    // ...and the scan agrees with the metrics' own all-pairs functions.
    CHECK(same_bits(ref.separation.distance, min_separation(st).distance));
    CHECK(ref.separation.uav_a == min_separation(st).uav_a);
    CHECK(ref.separation.uav_b == min_separation(st).uav_b);
    CHECK(same_bits(ref.clearance.distance, min_clearance(st, ob).distance));
    CHECK(ref.clearance.uav == min_clearance(st, ob).uav);
    CHECK(ref.clearance.obstacle == min_clearance(st, ob).obstacle);
  }
}

TEST_CASE("a grid box query visits exactly the points in the box, each once", "[broadphase]") {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-500, 500);
  std::vector<Vec3<double>> pts(700);
  for (auto& p : pts) p = {u(g), u(g), u(g) / 10};
  pts[3] = {1e12, 0, 0};  // a huge spread forces coarser cells
  PointGrid<double> grid;
  grid.reserve(pts.size());
  for (double cell : {7.0, 60.0, 2000.0}) {
    grid.build(
        pts.size(), [&](std::size_t i) -> const Vec3<double>& { return pts[i]; }, cell);
    for (int q = 0; q < 200; ++q) {
      const Vec3<double> c(u(g), u(g), u(g) / 10);
      const double r = q % 10 == 0 ? 2e12 : std::abs(u(g)) / 4;
      const Box3<double> box = Box3<double>::around(c, r);
      std::vector<std::size_t> got, want;
      grid.for_each_in_box(box, [&](std::size_t i, const Vec3<double>& p) {
        CHECK(same_bits(p, pts[i]));
        if ((box.lo.array() <= p.array()).all() && (p.array() <= box.hi.array()).all())
          got.push_back(i);
      });
      for (std::size_t i = 0; i < pts.size(); ++i)
        if ((box.lo.array() <= pts[i].array()).all() && (pts[i].array() <= box.hi.array()).all())
          want.push_back(i);
      std::vector<std::size_t> sorted = got;
      std::sort(sorted.begin(), sorted.end());
      CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());  // no duplicates
      CHECK(sorted == want);
    }
  }
}

TEST_CASE("an obstacle's bounding box holds its whole surface", "[broadphase]") {
  std::mt19937_64 g(8);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int k = 0; k < 3000; ++k) {
    Obstacle<double> o;
    o.shape = static_cast<ObstacleShape>(k % 3);
    o.position = {u(g), u(g), u(g)};
    o.radius = 1 + std::abs(u(g)) / 4;
    o.height = 1 + std::abs(u(g));
    const Box3<double> box = bounding_box(o);
    // The closest surface point of any outside point lies on the surface, hence in the box; and
    // the box distance never exceeds the surface distance (what makes culling conservative).
    const Vec3<double> p(u(g) * 2, u(g) * 2, u(g) * 2);
    const SurfacePoint<double> sp = closest_surface_point(o, p);
    CHECK(box.inflated(1e-9).squared_distance(sp.point) == 0.0);
    if (sp.signed_distance > 0)
      CHECK(std::sqrt(box.squared_distance(p)) <= sp.signed_distance + 1e-9);
  }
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

TEST_CASE("FormationMetrics::edges lists the graph edges a < b in order", "[metrics]") {
  const Scenario<double> sc = crowded(12, 0, 200, Algorithm::iapf_consensus, 25);
  const FormationMetrics<double> fm(sc);
  std::vector<IndexPair> want;
  for (std::size_t a = 0; a < sc.size(); ++a)
    for (std::size_t b = a + 1; b < sc.size(); ++b)
      if (fm.linked(a, b)) want.emplace_back(std::uint32_t(a), std::uint32_t(b));
  CHECK(want.size() == 24);  // ring i +- 1, i +- 2 over 12 UAVs
  CHECK(fm.edges() == want);
}

// ---- the sparse graph form (Scenario::edges) -------------------------------------------------

namespace {

/// The graph of matrix `a` (expected distances `d`, or none) written as edges by hand: each
/// undirected link once, in shuffled order and orientation, or every entry a_ij > 0 when
/// directed; per-edge expected distances when there is a matrix.
Scenario<double> with_edges(Scenario<double> sc, const MatrixX<double>& a, bool undirected,
                            unsigned seed, const MatrixX<double>* d = nullptr) {
  std::mt19937 g(seed);
  sc.edges.clear();
  sc.undirected = undirected;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (i == j || !(a(i, j) > 0) || (undirected && j < i)) continue;
      GraphEdge<double> e;
      e.i = std::size_t(i);
      e.j = std::size_t(j);
      e.weight = a(i, j);
      if (d) e.expected_distance = (*d)(i, j);
      if (undirected && g() % 2) std::swap(e.i, e.j);
      sc.edges.push_back(e);
    }
  std::shuffle(sc.edges.begin(), sc.edges.end(), g);
  return sc;
}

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

std::vector<std::string> issue_lines(const ConfigIssues& issues) {
  std::vector<std::string> out;
  for (const auto& i : issues) out.push_back(i.path + ": " + i.message);
  return out;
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

TEST_CASE("validate names each problem of graph.edges", "[simulator][graph][validation]") {
  Scenario<double> sc = crowded(5, 0, 200, Algorithm::iapf_consensus, 27);
  const Scenario<double> ok = with_edges(sc, ring_adjacency(5), true, 3);
  REQUIRE(validate(ok).empty());
  const auto edge = [](std::size_t i, std::size_t j, double w) {
    GraphEdge<double> e;
    e.i = i;
    e.j = j;
    e.weight = w;
    return e;
  };
  SECTION("ids, self loops, weights, expected distances, repeats") {
    Scenario<double> bad = ok;
    bad.edges = {edge(0, 1, 1), edge(1, 2, 1), edge(2, 3, 1), edge(3, 4, 1)};
    bad.edges.push_back(edge(7, 2, 1));   // 4
    bad.edges.push_back(edge(2, 2, 1));   // 5
    bad.edges.push_back(edge(0, 4, -1));  // 6
    bad.edges.push_back(edge(2, 1, 1));   // 7: 1-2 again, the other way round
    bad.edges.push_back(edge(0, 2, 1));   // 8
    bad.edges.back().expected_distance = 0.0;
    bad.edges.push_back(edge(0, 1, 2));  // 9: 0-1 again
    const std::vector<std::string> want = {
        "graph.edges[4][0]: UAV index 7 does not exist (5 UAVs, 0-based indices)",
        "graph.edges[5]: a self loop (UAV 3 to itself): the diagonal must be 0 (a_ii = 0)",
        "graph.edges[6][2]: weights must be finite and > 0, got -1",
        "graph.edges[8][3]: linked UAVs 1 and 3 need an expected distance d_uij > 0, got 0",
        "graph.edges[7]: duplicate edge: UAVs 3 and 2 are already linked by graph.edges[1] "
        "(graph.undirected: list each link once)",
        "graph.edges[9]: duplicate edge: UAVs 1 and 2 are already linked by graph.edges[0] "
        "(graph.undirected: list each link once)",
    };
    CHECK(issue_lines(validate(bad)) == want);
    bad.undirected = false;  // directed: 2 <- 1 and 1 <- 2 are different entries
    const std::vector<std::string> lines = issue_lines(validate(bad));
    CHECK(std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
            return l.find("duplicate") != std::string::npos;
          }) == 1);
  }
  SECTION("no links between several UAVs") {
    Scenario<double> neither = ok;
    neither.edges.clear();
    CHECK(issue_lines(validate(neither)) ==
          std::vector<std::string>{
              "graph.adjacency: missing: give graph.adjacency (5 x 5) or graph.edges (the links)"});
  }
  SECTION("spanning tree: undirected connectivity, directed reachability from a root") {
    Scenario<double> cut = ok;
    cut.edges = {edge(0, 1, 1), edge(1, 2, 1), edge(3, 4, 1)};
    REQUIRE(validate(cut).size() == 1);
    CHECK(validate(cut)[0].path == "graph.edges");
    CHECK_THAT(validate(cut)[0].message, Catch::Contains("no spanning tree"));
    cut.edges.push_back(edge(2, 3, 1));
    CHECK(validate(cut).empty());
    Scenario<double> directed = ok;
    directed.undirected = false;
    directed.edges = {edge(1, 0, 1), edge(2, 1, 1), edge(3, 2, 1), edge(4, 2, 1)};  // from UAV 1
    CHECK(validate(directed).empty());
    directed.edges[0] = edge(2, 0, 1);  // now neither UAV 1 nor UAV 2 receives from anyone
    CHECK_FALSE(validate(directed).empty());
  }
  SECTION("offsets that give a zero expected distance are named as in the dense form") {
    Scenario<double> dense = sc, sparse = ok;
    dense.uavs[3].formation_offset = dense.uavs[2].formation_offset;
    sparse.uavs[3].formation_offset = sparse.uavs[2].formation_offset;
    CHECK(issue_lines(validate(dense)) == issue_lines(validate(sparse)));
    CHECK_FALSE(validate(sparse).empty());
  }
}

namespace {

/// validate()'s geometric checks as they were, scanning every UAV against every obstacle and UAV:
/// the reference the culled checks must equal message for message.
std::vector<std::string> geometry_reference(const Scenario<double>& sc) {
  std::vector<std::string> out;
  const std::size_t n = sc.size();
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
      const double d =
          closest_surface_point(sc.obstacles[o].at(0.0), sc.uavs[k].start.position).signed_distance;
      if (d <= 0)
        out.push_back("uavs[" + std::to_string(k) + "].position: starts inside obstacles[" +
                      std::to_string(o) + "] (signed distance " + detail::format_value(d) + " m)");
    }
    for (std::size_t j = k + 1; j < n; ++j) {
      const double d = (sc.uavs[k].start.position - sc.uavs[j].start.position).norm();
      if (d < sc.safety_distance)
        out.push_back("uavs[" + std::to_string(j) + "].position: starts " +
                      detail::format_value(d) + " m from uavs[" + std::to_string(k) +
                      "], closer than safety.uav_separation (" +
                      detail::format_value(sc.safety_distance) + " m)");
    }
  }
  const double shell = sc.controller.repulsive.d_min;
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
      if (sc.obstacles[o].moving) continue;
      const double d =
          closest_surface_point(sc.obstacles[o].body, sc.uavs[k].target).signed_distance;
      const std::string O = "obstacles[" + std::to_string(o) + "]";
      if (d < 0)
        out.push_back("uavs[" + std::to_string(k) + "].target: lies inside " + O +
                      " (signed distance " + detail::format_value(d) +
                      " m): the UAV cannot arrive");
      else if (d <= shell - sc.stop.arrival_tolerance)
        out.push_back(
            "uavs[" + std::to_string(k) + "].target: lies " + detail::format_value(d) + " m from " +
            O + ", inside its controller.repulsive.d_min (" + detail::format_value(shell) +
            " m) shell by more than stop.arrival_tolerance (" +
            detail::format_value(sc.stop.arrival_tolerance) + " m): the UAV cannot arrive");
    }
  return out;
}

}  // namespace

TEST_CASE("validate's culled geometric checks report exactly what scanning every pair reports",
          "[simulator][validation][broadphase]") {
  std::mt19937_64 g(31);
  std::size_t reported = 0, starts_inside = 0, too_close = 0, targets = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Scenario<double> sc = crowded(40, 0, 200, Algorithm::iapf_consensus, 40 + unsigned(trial));
    std::uniform_real_distribution<double> u(0, 200);
    sc.controller.repulsive.d_min = 2 + trial % 4;  // a shell deeper than the tolerance at times
    sc.stop.arrival_tolerance = 0.5 + 0.5 * (trial % 3);
    sc.safety_distance = trial % 5 == 0 ? 0.0 : 4.0 + 6.0 * (trial % 3);
    for (int o = 0; o < 60; ++o) {
      ObstacleTrack<double> t;
      t.body.shape = static_cast<ObstacleShape>(o % 3);
      t.body.radius = 3 + 5 * (o % 4);
      t.body.height = 40;
      t.body.position = {u(g), u(g), t.body.shape == ObstacleShape::sphere ? u(g) : 0.0};
      if (o % 5 == 0) {
        t.moving = true;
        t.end = t.body.position + Vec3<double>(30, 0, 0);
        t.speed = 2;
      }
      // Some exactly on a start or a target, or just on the d_omin shell around a target.
      if (o % 7 == 1) t.body.position = sc.uavs[std::size_t(o) % sc.size()].start.position;
      if (o % 7 == 2 && t.body.shape == ObstacleShape::sphere)
        t.body.position =
            sc.uavs[std::size_t(o) % sc.size()].target +
            Vec3<double>(t.body.radius + sc.controller.repulsive.d_min - sc.stop.arrival_tolerance,
                         0, 0);
      sc.obstacles.push_back(t);
    }
    // Coincident and near starts; a far outlier.
    sc.uavs[3].start.position = sc.uavs[2].start.position;
    sc.uavs[5].start.position = sc.uavs[4].start.position + Vec3<double>(0, 0, 3.999999);
    sc.uavs[7].start.position = {1e7, -3e6, 2e5};
    const std::vector<std::string> want = geometry_reference(sc);
    const std::vector<std::string> got = issue_lines(validate(sc));
    REQUIRE(got == want);
    reported += want.size();
    for (const std::string& l : want) {
      starts_inside += l.find("starts inside") != std::string::npos;
      too_close += l.find("closer than") != std::string::npos;
      targets += l.find(".target:") != std::string::npos;
    }
  }
  CHECK(starts_inside > 10);  // every kind of message was compared, many times
  CHECK(too_close > 10);
  CHECK(targets > 10);
  CHECK(reported > 50);
}
