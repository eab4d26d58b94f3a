#include "recorder.hpp"

#include <cstdio>
#include <filesystem>

namespace iapf::cli {

const char* shape_name(ObstacleShape s) noexcept {
  switch (s) {
    case ObstacleShape::sphere:
      return "sphere";
    case ObstacleShape::cylinder:
      return "cylinder";
    case ObstacleShape::hemisphere:
      return "hemisphere";
  }
  return "?";
}

bool Recorder::open(const std::string& dir) {
  const std::filesystem::path d(dir);
  const std::string traj = (d / "trajectories.csv").string();
  const std::string obst = (d / "obstacles.csv").string();
  for (const std::string& stale : {traj, obst}) {
    std::error_code ec;
    std::filesystem::remove(stale, ec);
    if (ec) {
      error_ = "cannot remove the earlier " + stale + ": " + ec.message();
      return false;
    }
  }
  if (!trajectories_.open(traj) || !obstacles_.open(obst)) return false;
  trajectories_.header("t,uav,x,y,z,vx,vy,vz,ux,uy,uz,speed,dist_to_target,barrier");
  obstacles_.header("t,obstacle,type,x,y,z,vx,vy,vz,radius,height");
  return true;
}

void Recorder::record(const Simulator<double>& sim) {
  const double t = sim.time();
  const auto& states = sim.states();
  const auto& outputs = sim.outputs();
  const auto& uavs = sim.scenario().uavs;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const AgentState<double>& s = states[k];
    const ControlOutput<double>& u = outputs[k];
    CsvFile& f = trajectories_;
    f.field(t);
    f.field(static_cast<long long>(k + 1));
    for (int i = 0; i < 3; ++i) f.field(s.position[i]);
    for (int i = 0; i < 3; ++i) f.field(s.velocity[i]);
    for (int i = 0; i < 3; ++i) f.field(u.acceleration[i]);
    f.field(s.velocity.norm());
    f.field((s.position - uavs[k].target).norm());
    f.field(static_cast<long long>(u.barrier ? 1 : 0));
    f.end_row();
  }
  const auto& tracks = sim.scenario().obstacles;
  const auto& now = sim.obstacles();
  for (std::size_t o = 0; o < now.size(); ++o) {
    if (records_ > 0 && !tracks[o].moving) continue;
    const Obstacle<double>& b = now[o];
    CsvFile& f = obstacles_;
    f.field(t);
    f.field(static_cast<long long>(o));
    f.field(shape_name(b.shape));
    for (int i = 0; i < 3; ++i) f.field(b.position[i]);
    for (int i = 0; i < 3; ++i) f.field(b.velocity[i]);
    f.field(b.radius);
    if (b.shape == ObstacleShape::cylinder)
      f.field(b.height);
    else
      f.empty_field();
    f.end_row();
  }
  ++records_;
}

std::string Recorder::error() const {
  if (!error_.empty()) return error_;
  if (trajectories_.failed()) return trajectories_.error();
  if (obstacles_.failed()) return obstacles_.error();
  return "";
}

bool Recorder::commit() {
  if (failed()) {
    discard();
    return false;
  }
  if (!obstacles_.commit()) {
    trajectories_.discard();
    return false;
  }
  if (!trajectories_.commit()) {
    std::remove(obstacles_.final_path().c_str());  // both or neither
    return false;
  }
  return true;
}

std::vector<std::string> Recorder::discard() {
  std::vector<std::string> removed;
  for (CsvFile* f : {&trajectories_, &obstacles_}) {
    const std::string p = f->discard();
    if (!p.empty()) removed.push_back(p);
  }
  return removed;
}

}  // namespace iapf::cli
