// YAML -> iapf::Scenario<double>: the schema. See scenario_yaml.hpp for the contract; the generic
// reading (typed values, locations, overrides) is yaml_reader.{hpp,cpp}.
#include "scenario_yaml.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "yaml_reader.hpp"

namespace iapf::cli {

namespace {

using MatrixXd = MatrixX<double>;

class ScenarioConverter {
 public:
  ScenarioConverter(const std::string& file, const std::vector<Override>& overrides)
      : r_(file, overrides) {}

  LoadResult run() {
    LoadResult result;
    try {
      YAML::Node root;
      if (r_.load(root)) {
        convert(root);
        if (root_ok_) validate_with_library();
      }
    } catch (const YAML::Exception& e) {
      r_.add({r_.mark_location(e.mark), "", "YAML: " + e.msg});
    }
    std::vector<Diagnostic>& errors = r_.errors();
    std::stable_sort(errors.begin(), errors.end(), [](const Diagnostic& a, const Diagnostic& b) {
      return std::make_pair(a.where.line, a.where.column) <
             std::make_pair(b.where.line, b.where.column);
    });
    result.errors = std::move(errors);
    result.scenario = std::move(sc_);
    return result;
  }

 private:
  using Map = YamlReader::Map;

  /// An n x n matrix as a list of n lists of n numbers; n < 0: any rectangular shape.
  bool read_matrix(const YAML::Node& node, const std::string& path, long n, MatrixXd& out) {
    const std::string shape =
        n >= 0 ? std::to_string(n) + " x " + std::to_string(n) + " (one row and column per UAV)"
               : "n x n";
    if (!node.IsSequence()) {
      r_.fail(path, "expected a list of lists of numbers, " + shape + ", got " + describe(node));
      return false;
    }
    const long rows = static_cast<long>(node.size());
    if (n >= 0 && rows != n) {
      r_.fail(path, "expected " + std::to_string(n) + (n == 1 ? " row" : " rows") + " (uavs has " +
                        std::to_string(n) + (n == 1 ? " UAV" : " UAVs") + "), got " +
                        std::to_string(rows));
      return false;
    }
    const long cols =
        n >= 0 ? n : (rows > 0 && node[0].IsSequence() ? static_cast<long>(node[0].size()) : 0);
    MatrixXd m = MatrixXd::Zero(rows, cols);
    bool ok = true;
    for (long i = 0; i < rows; ++i) {
      const YAML::Node row = node[static_cast<std::size_t>(i)];
      const std::string rp = index_path(path, static_cast<std::size_t>(i));
      r_.note(rp, row);
      if (!row.IsSequence() || static_cast<long>(row.size()) != cols) {
        r_.fail(rp, "expected a list of " + std::to_string(cols) + " numbers (one per UAV), got " +
                        describe(row));
        ok = false;
        continue;
      }
      for (long j = 0; j < cols; ++j) {
        const YAML::Node v = row[static_cast<std::size_t>(j)];
        const std::string vp = index_path(rp, static_cast<std::size_t>(j));
        r_.note(vp, v);
        ok = r_.read_number(v, vp, m(i, j)) && ok;
      }
    }
    if (ok) out = std::move(m);
    return ok;
  }

  void convert(const YAML::Node& doc) {
    static const std::vector<std::string> keys = {
        "name",       "algorithm", "time", "stop",  "safety",    "dynamics", "sensing",
        "controller", "formation", "uavs", "graph", "obstacles", "metrics", "communication"};
    if (doc.IsDefined() && !doc.IsNull() && !doc.IsMap()) {
      r_.fail("",
              "a scenario file is a map of keys (name, time, uavs, graph, obstacles, ...), got " +
                  describe(doc));
      return;
    }
    const Map root = r_.open_map(doc, "", keys);
    if (!root.ok) return;
    root_ok_ = true;

    if (r_.has(root, "name")) r_.read_string(r_.get(root, "name"), "name", sc_.name);
    if (r_.has(root, "algorithm"))
      r_.read_choice(r_.get(root, "algorithm"), "algorithm", algorithm_names(),
                     sc_.controller.algorithm);

    const Map time = r_.sub(root, "time", {"dt", "duration", "record_interval"});
    r_.number(time, "dt", sc_.dt);
    r_.number(time, "duration", sc_.duration);
    r_.number(time, "record_interval", sc_.record_interval);

    const Map stop = r_.sub(
        root, "stop", {"when_all_arrived", "arrival_tolerance", "arrival_speed", "hold_time"});
    r_.boolean(stop, "when_all_arrived", sc_.stop.when_all_arrived);
    r_.number(stop, "arrival_tolerance", sc_.stop.arrival_tolerance);
    r_.number(stop, "arrival_speed", sc_.stop.arrival_speed);
    r_.number(stop, "hold_time", sc_.stop.hold_time);

    r_.number(r_.sub(root, "safety", {"uav_separation"}), "uav_separation", sc_.safety_distance);
    const Map dynamics = r_.sub(root, "dynamics", {"max_speed", "acceleration_lag"});
    r_.number(dynamics, "max_speed", sc_.dynamics.max_speed);
    r_.number(dynamics, "acceleration_lag", sc_.dynamics.acceleration_lag);
    const Map sensing =
        r_.sub(root, "sensing", {"uav_range", "position_noise", "velocity_noise", "seed"});
    r_.number(sensing, "uav_range", sc_.sensing_range);
    r_.number(sensing, "position_noise", sc_.sensing_noise.position);
    r_.number(sensing, "velocity_noise", sc_.sensing_noise.velocity);
    seed(sensing, "seed", sc_.sensing_noise.seed);

    const Map comm = r_.sub(root, "communication",
                            {"period", "delay", "jitter", "loss", "burst_length", "range", "seed"});
    CommunicationParams<double>& cp = sc_.communication;
    r_.number(comm, "period", cp.period);
    r_.number(comm, "delay", cp.delay);
    r_.number(comm, "jitter", cp.jitter);
    r_.number(comm, "loss", cp.loss);
    r_.number(comm, "burst_length", cp.burst_length);
    r_.number(comm, "range", cp.range);
    seed(comm, "seed", cp.seed);

    convert_controller(root);
    convert_metrics(root);

    const Map formation = r_.sub(root, "formation", {"target"});
    if (r_.has(formation, "target"))
      formation_target_ =
          r_.read_vec3(r_.get(formation, "target"), "formation.target", formation_centre_)
              ? Given::ok
              : Given::failed;

    convert_uavs(root);
    convert_graph(root);
    convert_obstacles(root);
  }

  /// A random seed: an integer from 0 to 2^53 (every such integer is exact in a double).
  void seed(const Map& m, const char* key, std::uint64_t& out) {
    if (!r_.has(m, key)) return;
    const std::string path = child_path(m.path, key);
    double x = 0;
    if (!r_.read_number(r_.get(m, key), path, x)) return;
    if (!(x >= 0 && x <= 9007199254740992.0 && x == std::floor(x))) {
      r_.fail(path, "expected an integer from 0 to 2^53 (9007199254740992), got " +
                        r_.get(m, key).Scalar());
      return;
    }
    out = static_cast<std::uint64_t>(x);
  }

  static std::vector<std::pair<std::string, Algorithm>> algorithm_names() {
    std::vector<std::pair<std::string, Algorithm>> out;
    for (const char* name :
         {"A1", "A2", "A3", "A4", "classic_apf", "iapf", "ref27", "iapf_consensus", "robust",
          "a3_static_repulsion", "ref27_static_repulsion"}) {
      Algorithm a{};
      if (parse_algorithm(name, a)) out.emplace_back(name, a);
    }
    return out;
  }

  void convert_controller(const Map& root) {
    ControllerParams<double>& c = sc_.controller;
    const Map m =
        r_.sub(root, "controller",
               {"gains", "attractive", "repulsive", "inter_uav", "classic", "scales", "unlinked",
                "velocity_damping", "max_acceleration", "message_timeout",
                "message_future_tolerance", "extrapolate_messages", "distance_backend",
                "robust"});
    const Map gains = r_.sub(m, "gains", {"gamma1", "gamma2", "gamma3"});
    r_.number(gains, "gamma1", c.gains.gamma1);
    r_.number(gains, "gamma2", c.gains.gamma2);
    r_.number(gains, "gamma3", c.gains.gamma3);

    r_.number(r_.sub(m, "attractive", {"switch_distance"}), "switch_distance",
              c.attractive.switch_distance);

    const Map rep = r_.sub(m, "repulsive", {"d_min", "d_max", "q", "x_op"});
    r_.number(rep, "d_min", c.repulsive.d_min);
    r_.number(rep, "d_max", c.repulsive.d_max);
    r_.number(rep, "q", c.repulsive.q);
    r_.choice<SurfacePointRule>(rep, "x_op",
                                {{"closest_point", SurfacePointRule::closest_point},
                                 {"centre_line", SurfacePointRule::centre_line}},
                                c.surface_point);

    const Map iu = r_.sub(m, "inter_uav", {"d_min", "d_max", "attraction", "inner_region"});
    r_.number(iu, "d_min", c.inter_uav.d_min);
    r_.number(iu, "d_max", c.inter_uav.d_max);
    r_.choice<InterUavAttraction>(
        iu, "attraction",
        {{"literal", InterUavAttraction::literal}, {"deviation", InterUavAttraction::deviation}},
        c.inter_uav.attraction);
    r_.choice<InnerRegion>(iu, "inner_region",
                           {{"zero", InnerRegion::zero}, {"barrier", InnerRegion::barrier}},
                           c.inter_uav.inner_region);

    const Map cl =
        r_.sub(m, "classic", {"attractive_gain", "repulsive_gain", "influence_distance"});
    r_.number(cl, "attractive_gain", c.classic.attractive_gain);
    r_.number(cl, "repulsive_gain", c.classic.repulsive_gain);
    r_.number(cl, "influence_distance", c.classic.influence_distance);

    const Map sc =
        r_.sub(m, "scales", {"length_unit", "velocity_unit", "exponent_cap", "force_limit"});
    r_.number(sc, "length_unit", c.scales.length_unit);
    r_.number(sc, "velocity_unit", c.scales.velocity_unit);
    r_.number(sc, "exponent_cap", c.scales.exponent_cap);
    r_.number(sc, "force_limit", c.scales.force_limit);

    const Map ul = r_.sub(m, "unlinked", {"weight", "distance"});
    r_.number(ul, "weight", c.unlinked_weight);
    r_.number(ul, "distance", c.unlinked_distance);

    r_.number(m, "velocity_damping", c.velocity_damping);
    r_.number(m, "max_acceleration", c.max_acceleration);
    r_.number(m, "message_timeout", c.message_timeout);
    r_.number(m, "message_future_tolerance", c.message_future_tolerance);
    r_.boolean(m, "extrapolate_messages", c.extrapolate_messages);
    convert_robust(m, c.robust);
    r_.choice<DistanceBackend>(
        m, "distance_backend",
        {{"closed_form", DistanceBackend::closed_form}, {"fcl", DistanceBackend::fcl}},
        sc_.distance_backend);
  }

  /// controller.robust (the robust algorithm's parameters; ours). cruise_speed defaults to
  /// dynamics.max_speed: the formation flies as fast as the vehicles may.
  void convert_robust(const Map& controller, RobustParams<double>& r) {
    const Map m = r_.sub(controller, "robust",
                         {"cruise_speed", "approach_gain", "velocity_gain", "formation_gain",
                          "formation_speed", "velocity_consensus_gain", "obstacle_range",
                          "obstacle_margin", "separation_distance", "separation_range",
                          "braking_fraction", "max_acceleration", "escape_gain",
                          "escape_memory_speed", "virtual_obstacle_radius",
                          "virtual_obstacle_lifetime", "stuck_time"});
    r.cruise_speed = sc_.dynamics.max_speed;
    r_.number(m, "cruise_speed", r.cruise_speed);
    r_.number(m, "approach_gain", r.approach_gain);
    r_.number(m, "velocity_gain", r.velocity_gain);
    r_.number(m, "formation_gain", r.formation_gain);
    r_.number(m, "formation_speed", r.formation_speed);
    r_.number(m, "velocity_consensus_gain", r.velocity_consensus_gain);
    r_.number(m, "obstacle_range", r.obstacle_range);
    r_.number(m, "obstacle_margin", r.obstacle_margin);
    r_.number(m, "separation_distance", r.separation_distance);
    r_.number(m, "separation_range", r.separation_range);
    r_.number(m, "braking_fraction", r.braking_fraction);
    r_.number(m, "max_acceleration", r.max_acceleration);
    r_.number(m, "escape_gain", r.escape_gain);
    r_.number(m, "escape_memory_speed", r.escape_memory_speed);
    r_.number(m, "virtual_obstacle_radius", r.virtual_obstacle_radius);
    r_.number(m, "virtual_obstacle_lifetime", r.virtual_obstacle_lifetime);
    r_.number(m, "stuck_time", r.stuck_time);
  }

  void convert_metrics(const Map& root) {
    MetricParams<double>& p = sc_.metrics;
    const Map m = r_.sub(root, "metrics",
                         {"enabled", "formation_tolerance", "velocity_tolerance", "hold_time",
                          "stagnation_speed", "stagnation_time", "trapped_window",
                          "trapped_progress", "encounter_distance"});
    r_.boolean(m, "enabled", p.enabled);
    r_.number(m, "formation_tolerance", p.formation_tolerance);
    r_.number(m, "velocity_tolerance", p.velocity_tolerance);
    r_.number(m, "hold_time", p.hold_time);
    r_.number(m, "stagnation_speed", p.stagnation_speed);
    r_.number(m, "stagnation_time", p.stagnation_time);
    r_.number(m, "trapped_window", p.trapped_window);
    r_.number(m, "trapped_progress", p.trapped_progress);
    if (r_.has(m, "encounter_distance")) {  // absent: controller.repulsive.d_max
      double d = 0;
      if (r_.read_number(r_.get(m, "encounter_distance"), "metrics.encounter_distance", d))
        p.encounter_distance = d;
    }
  }

  void convert_uavs(const Map& root) {
    if (!r_.has(root, "uavs")) {
      r_.missing(root, "uavs", "the list of UAVs, each with position and target");
      return;
    }
    const YAML::Node list = r_.get(root, "uavs");
    if (list.IsNull()) return;  // "uavs:" with nothing: iapf::validate reports "needs at least one"
    if (!list.IsSequence()) {
      r_.fail("uavs", "expected a list of UAVs (each a map with position and target), got " +
                          describe(list));
      return;
    }
    uav_count_ = static_cast<long>(list.size());
    sc_.uavs.resize(list.size());
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string P = index_path("uavs", k);
      r_.note(P, list[k]);
      UavSpec<double>& u = sc_.uavs[k];
      const Map m = r_.open_map(list[k], P,
                                {"position", "velocity", "target", "offset", "expected_velocity"});
      if (!m.ok) continue;
      if (r_.has(m, "position"))
        r_.read_vec3(r_.get(m, "position"), P + ".position", u.start.position);
      else
        r_.missing(m, "position", "the start position [x, y, z] in m");
      r_.vec3(m, "velocity", u.start.velocity);
      r_.vec3(m, "offset", u.formation_offset);
      r_.vec3(m, "expected_velocity", u.expected_velocity);
      if (r_.has(m, "target")) {
        r_.read_vec3(r_.get(m, "target"), P + ".target", u.target);
      } else if (formation_target_ == Given::ok) {
        u.target = formation_centre_ + u.formation_offset;
      } else if (formation_target_ == Given::absent) {
        r_.missing(m, "target",
                   "the target [x, y, z] in m, or give formation.target and an offset");
      }
    }
  }

  void convert_graph(const Map& root) {
    const long n = uav_count_;
    const Map g = r_.sub(root, "graph", {"undirected", "adjacency", "edges", "expected_distance"});
    r_.boolean(g, "undirected", sc_.undirected);
    const bool dense = r_.has(g, "adjacency"), sparse = r_.has(g, "edges");
    MatrixXd adjacency, expected;  // the dense form, converted to edges at the end
    if (dense && sparse) {
      r_.fail("graph.edges",
              "give either graph.adjacency (the n x n matrix) or graph.edges (the list of links), "
              "not both");
      graph_failed_ = true;
    } else if (sparse) {
      if (!read_edges(r_.get(g, "edges"), n)) graph_failed_ = true;
    } else if (dense) {
      if (!read_matrix(r_.get(g, "adjacency"), "graph.adjacency", n, adjacency))
        graph_failed_ = true;
    } else if (n > 1) {
      r_.fail("graph.adjacency", "required key missing (an " + std::to_string(n) + " x " +
                                     std::to_string(n) +
                                     " list of lists: a_ij > 0 when UAV i receives from UAV j; "
                                     "or graph.edges, a list of links [i, j, a_ij])");
      graph_failed_ = true;
    }  // else one UAV (or none): no links
    if (r_.has(g, "expected_distance")) {
      const YAML::Node e = r_.get(g, "expected_distance");
      if (e.IsScalar()) {
        double d = 0;
        if (!r_.read_number(e, "graph.expected_distance", d))
          expected_failed_ = true;
        else if (sparse)  // every edge without its own d_uij
          for (GraphEdge<double>& edge : sc_.edges) {
            if (!edge.expected_distance) edge.expected_distance = d;
          }
        else
          expected = MatrixXd::Constant(std::max(n, 0L), std::max(n, 0L), d);
      } else if (sparse) {
        r_.fail("graph.expected_distance",
                "with graph.edges, expected distances are one number for every edge, or each "
                "edge's own as its 4th element [i, j, a_ij, d_uij]; got " +
                    describe(e));
        expected_failed_ = true;
      } else if (!read_matrix(e, "graph.expected_distance", n, expected)) {
        expected_failed_ = true;
      }
    }
    // A graph that could not be read is replaced by a valid stand-in (a chain with unit weights
    // and unit distances, as edges: O(n) whatever n) so that iapf::validate still checks
    // everything else.
    if (n > 0 && graph_failed_) {
      sc_.edges.clear();
      for (long i = 0; i + 1 < n; ++i) {
        GraphEdge<double> edge;
        edge.i = static_cast<std::size_t>(i);
        edge.j = static_cast<std::size_t>(i + 1);
        edge.expected_distance = 1.0;
        sc_.edges.push_back(edge);
      }
      sc_.undirected = true;
    } else if (n > 0 && expected_failed_) {
      if (sparse)
        for (GraphEdge<double>& edge : sc_.edges) edge.expected_distance = 1.0;
      else
        expected = MatrixXd::Ones(n, n);
    }
    if (n > 0 && dense && !graph_failed_) convert_adjacency(adjacency, expected);
  }

  /// graph.adjacency (and a graph.expected_distance matrix, if given) -> Scenario::edges. The
  /// matrix is checked here (validate_adjacency); iapf::validate reports those problems where it
  /// reports any graph problem (see from_adjacency()). A valid matrix gives every a_ij > 0 as a
  /// directed edge (undirected = false once the symmetry is checked): the same link lists as the
  /// matrix's rows. An invalid one gives a self loop, so that iapf::validate stops checking
  /// where it stops for any invalid graph; from_adjacency() puts the matrix's problems in its
  /// place.
  void convert_adjacency(const MatrixXd& adjacency, const MatrixXd& expected) {
    dense_graph_ = true;
    adjacency_issues_ = validate_adjacency(adjacency, sc_.undirected);
    if (!adjacency_issues_.empty()) {
      sc_.edges.assign(1, GraphEdge<double>{});  // 0 -> 0
      return;
    }
    sc_.edges = edges_from_adjacency(adjacency, expected.size() > 0 ? &expected : nullptr);
    sc_.undirected = false;
  }

  /// graph.edges: a list of links [i, j], [i, j, a_ij] or [i, j, a_ij, d_uij] with 1-based UAV
  /// ids (UAV i receives from UAV j; weight 1 when not given). The ids are checked here; the
  /// rest (self loops, repeats, weights, distances, spanning tree) by iapf::validate.
  bool read_edges(const YAML::Node& node, long n) {
    if (n <= 0) return true;  // no UAVs (reported with uavs): no graph to check
    const std::string path = "graph.edges";
    const std::string uavs = std::to_string(n) + (n == 1 ? " UAV" : " UAVs");
    if (!node.IsSequence()) {
      r_.fail(path, "expected a list of links [i, j, a_ij] (UAV i receives from UAV j, ids 1 to " +
                        std::to_string(n) + "), got " + describe(node));
      return false;
    }
    if (node.size() == 0) {
      if (n > 1) {
        r_.fail(path, "the graph has no spanning tree (assumption 3): the list of links is empty");
        return false;
      }
      return true;  // one UAV: no links
    }
    std::vector<GraphEdge<double>> edges;
    edges.reserve(node.size());
    bool ok = true;
    for (std::size_t k = 0; k < node.size(); ++k) {
      const YAML::Node item = node[k];
      const std::string ip = index_path(path, k);
      r_.note(ip, item);
      if (!item.IsSequence() || item.size() < 2 || item.size() > 4) {
        r_.fail(ip,
                "expected a link [i, j, a_ij] or [i, j, a_ij, d_uij] (UAV ids, weight, expected "
                "distance in m), got " +
                    describe(item));
        ok = false;
        continue;
      }
      GraphEdge<double> e;
      bool item_ok = true;
      for (std::size_t c = 0; c < 2; ++c) {
        const YAML::Node v = item[c];
        const std::string vp = index_path(ip, c);
        r_.note(vp, v);
        double x = 0;
        if (!r_.read_number(v, vp, x)) {
          item_ok = false;
        } else if (!(x == std::floor(x))) {
          r_.fail(vp, "expected a UAV id (an integer from 1 to " + std::to_string(n) + "), got " +
                          v.Scalar());
          item_ok = false;
        } else if (!(x >= 1 && x <= static_cast<double>(n))) {
          r_.fail(vp, "UAV id " + v.Scalar() + " does not exist (" + uavs + ")");
          item_ok = false;
        } else {
          (c == 0 ? e.i : e.j) = static_cast<std::size_t>(x) - 1;
        }
      }
      if (item.size() >= 3) {
        const std::string wp = index_path(ip, 2);
        r_.note(wp, item[2]);
        item_ok = r_.read_number(item[2], wp, e.weight) && item_ok;
      }
      if (item.size() == 4) {
        const std::string dp = index_path(ip, 3);
        r_.note(dp, item[3]);
        double d = 0;
        if (r_.read_number(item[3], dp, d))
          e.expected_distance = d;
        else
          item_ok = false;
      }
      if (item_ok)
        edges.push_back(e);
      else
        ok = false;
    }
    if (!ok) return false;
    sc_.edges = std::move(edges);
    return true;
  }

  void convert_obstacles(const Map& root) {
    if (!r_.has(root, "obstacles")) return;
    const YAML::Node list = r_.get(root, "obstacles");
    if (list.IsNull()) return;
    if (!list.IsSequence()) {
      r_.fail("obstacles",
              "expected a list of obstacles (each a map with type, position, radius), got " +
                  describe(list));
      return;
    }
    sc_.obstacles.resize(list.size());
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string P = index_path("obstacles", k);
      r_.note(P, list[k]);
      ObstacleTrack<double>& t = sc_.obstacles[k];
      const Map m = r_.open_map(list[k], P, {"type", "position", "radius", "height", "motion"});
      if (!m.ok) continue;
      bool type_ok = false;
      if (r_.has(m, "type"))
        type_ok = r_.read_choice<ObstacleShape>(r_.get(m, "type"), P + ".type",
                                                {{"sphere", ObstacleShape::sphere},
                                                 {"cylinder", ObstacleShape::cylinder},
                                                 {"hemisphere", ObstacleShape::hemisphere}},
                                                t.body.shape);
      else
        r_.missing(m, "type", "sphere, cylinder or hemisphere");
      if (r_.has(m, "position"))
        r_.read_vec3(r_.get(m, "position"), P + ".position", t.body.position);
      else
        r_.missing(m, "position", "[x, y, z] in m: sphere centre, or centre of the base disk");
      if (r_.has(m, "radius"))
        r_.read_number(r_.get(m, "radius"), P + ".radius", t.body.radius);
      else
        r_.missing(m, "radius", "in m");
      if (type_ok && t.body.shape == ObstacleShape::cylinder) {
        if (r_.has(m, "height"))
          r_.read_number(r_.get(m, "height"), P + ".height", t.body.height);
        else
          r_.missing(m, "height", "a cylinder's height in m");
      } else if (type_ok && r_.has(m, "height")) {
        r_.fail(P + ".height",
                std::string("only a cylinder has a height (this obstacle is a ") +
                    (t.body.shape == ObstacleShape::sphere ? "sphere" : "hemisphere") + ")");
      }
      if (r_.has(m, "motion")) {
        const Map mo = r_.open_map(r_.get(m, "motion"), P + ".motion", {"to", "speed"});
        if (!mo.ok) continue;
        t.moving = true;
        t.speed = 1;  // placeholders until read, so that a missing key reports only itself
        t.end = t.body.position;
        if (r_.has(mo, "to"))
          r_.read_vec3(r_.get(mo, "to"), P + ".motion.to", t.end);
        else
          r_.missing(mo, "to", "the end point [x, y, z] in m");
        if (r_.has(mo, "speed"))
          r_.read_number(r_.get(mo, "speed"), P + ".motion.speed", t.speed);
        else
          r_.missing(mo, "speed", "in m/s, > 0");
      }
    }
  }

  // ---- library validation ------------------------------------------------------------------

  /// The YAML key path of a library key path (the few fields whose key differs from the name).
  static std::string yaml_path(std::string p) {
    static const std::pair<const char*, const char*> renames[] = {
        {"controller.unlinked_weight", "controller.unlinked.weight"},
        {"controller.unlinked_distance", "controller.unlinked.distance"},
    };
    for (const auto& [from, to] : renames)
      if (p == from) return to;
    const std::string fo = ".formation_offset";
    if (p.size() > fo.size() && p.compare(p.size() - fo.size(), fo.size(), fo) == 0 &&
        p.rfind("uavs[", 0) == 0)
      p.replace(p.size() - fo.size(), fo.size(), ".offset");
    return p;
  }

  /// True when the issue follows from a value the loader already reported (left at its default).
  /// Splits the loader's failed paths into the entities they belong to ("uavs[3]" for
  /// "uavs[3].position") and the others, so that caused_by_loader_error() costs O(1) per entity
  /// named in an issue instead of O(failed paths): a scan of 20 000 failed UAVs for each of
  /// 200 000 issues took minutes (issue 13, item 9).
  void index_failed() {
    failed_entities_.clear();
    failed_other_.clear();
    failed_lists_.clear();
    for (const std::string& f : r_.failed()) {
      bool entity = false;
      for (const char* list : {"uavs[", "obstacles["}) {
        if (f.rfind(list, 0) != 0 || f.find(']') == std::string::npos) continue;
        failed_entities_.insert(f.substr(0, f.find(']') + 1));
        failed_lists_.insert(std::string(list, std::strlen(list) - 1));
        entity = true;
      }
      if (!entity) failed_other_.push_back(f);
    }
  }

  /// Whether any "uavs[N]" or "obstacles[N]" in text is a failed entity.
  bool names_failed_entity(const std::string& text) const {
    for (const char* list : {"uavs[", "obstacles["}) {
      for (std::size_t at = text.find(list); at != std::string::npos; at = text.find(list, at + 1)) {
        const std::size_t close = text.find(']', at);
        if (close == std::string::npos) break;
        if (failed_entities_.count(text.substr(at, close - at + 1))) return true;
      }
    }
    return false;
  }

  bool caused_by_loader_error(const std::string& path, const std::string& message) const {
    // Without UAVs there is no graph to check.
    if (uav_count_ == 0 && at_or_under(path, "graph")) return true;
    for (const std::string& f : failed_other_) {
      if (related(path, f)) return true;
      if (message.find(f) != std::string::npos) return true;
      const std::string c = "controller.";
      if (f.rfind(c, 0) == 0 && message.find(f.substr(c.size())) != std::string::npos) return true;
    }
    // A UAV or obstacle with a bad field: its position/size took defaults. The issue is at or
    // under it, mentions it, or is at one of its ancestors ("", "uavs").
    if (failed_entities_.empty()) return false;
    if (path.empty() || failed_lists_.count(path)) return true;
    return names_failed_entity(path) || names_failed_entity(message);
  }

  /// iapf::validate's issues for a graph given as graph.adjacency, in the file's terms: the
  /// matrix's own problems (adjacency_issues_) in place of the stand-in's self loop, and an
  /// expected distance of edge e at the matrix entry it came from.
  ConfigIssues from_adjacency(ConfigIssues issues) const {
    ConfigIssues out;
    bool replaced = false;
    const std::string edges = "graph.edges";
    for (ConfigIssue& i : issues) {
      if (!at_or_under(i.path, edges)) {
        out.push_back(std::move(i));
      } else if (!adjacency_issues_.empty()) {
        if (!replaced)
          for (const ConfigIssue& a : adjacency_issues_)
            out.push_back({"graph.adjacency" + a.path, a.message});
        replaced = true;
      } else if (i.path == edges) {  // no spanning tree (validate_adjacency() reports it first)
        i.path = "graph.adjacency";
        out.push_back(std::move(i));
      } else {  // "graph.edges[e]...": only [e][3], d_uij, can remain after validate_adjacency()
        std::size_t e = 0;
        const char* end = i.path.data() + i.path.size();
        const auto r = std::from_chars(i.path.data() + edges.size() + 1, end, e);
        if (r.ec == std::errc() && e < sc_.edges.size() && std::string(r.ptr, end) == "][3]")
          i.path = "graph.expected_distance[" + std::to_string(sc_.edges[e].i) + "][" +
                   std::to_string(sc_.edges[e].j) + "]";
        out.push_back(std::move(i));
      }
    }
    return out;
  }

  void validate_with_library() {
    ConfigIssues issues = iapf::validate(sc_);
    if (dense_graph_) issues = from_adjacency(std::move(issues));
    std::unordered_set<std::string> seen;
    for (const Diagnostic& e : r_.errors()) seen.insert(e.path + '\n' + e.message);
    index_failed();
    for (const ConfigIssue& i : issues) {
      std::string path = yaml_path(i.path);
      std::string message = i.message;
      if (caused_by_loader_error(path, message)) continue;
      // A set, not a scan of every error so far per issue: that was quadratic (issue 13, item 9).
      if (!seen.insert(path + '\n' + message).second) continue;
      r_.add({r_.locate(path), path, message});
    }
  }

  enum class Given { absent, ok, failed };

  YamlReader r_;
  Scenario<double> sc_;
  bool root_ok_ = false;
  long uav_count_ = 0;
  Given formation_target_ = Given::absent;
  Vec3<double> formation_centre_ = Vec3<double>::Zero();
  bool graph_failed_ = false;
  std::unordered_set<std::string> failed_entities_, failed_lists_;  ///< index_failed()
  std::vector<std::string> failed_other_;
  bool expected_failed_ = false;
  bool dense_graph_ = false;       ///< the graph came from graph.adjacency (convert_adjacency())
  ConfigIssues adjacency_issues_;  ///< validate_adjacency()'s, paths relative to graph.adjacency
};

}  // namespace

LoadResult load_scenario(const std::string& file, const std::vector<Override>& overrides) {
  try {
    return ScenarioConverter(file, overrides).run();
  } catch (const std::exception& e) {  // e.g. std::bad_alloc: still a diagnostic, never a crash
    LoadResult r;
    r.errors.push_back(
        file_problem(file, std::string("internal error while loading: ") + e.what()));
    return r;
  }
}

}  // namespace iapf::cli
