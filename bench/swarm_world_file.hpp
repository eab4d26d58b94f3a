// The swarm benchmark's world as a small binary file, so that another simulator (the RVO2-3D
// driver, bench/rvo2/rvo2_swarm.cpp) flies exactly the same UAVs from exactly the same starts to
// exactly the same goals as iapf_swarm_bench, without compiling iapf's generator (or Eigen).
// Standard C++ only, on purpose: the RVO2 driver includes this and RVO2-3D's headers, nothing of
// iapf.
//
// Layout (native byte order and IEEE doubles; written and read on the same machine):
//   char[8]  magic "IAPFSW01"
//   uint64   n (UAVs), m (obstacles, for the record: RVO2-3D has no obstacles), seed
//   double   cell [m] (one UAV per cell^3), side [m], dt [s], max_speed [m/s],
//            sensing_range [m], safety_distance [m]
//   n times  double start_position[3], start_velocity[3], goal[3]
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace iapf_bench {

struct WorldFileUav {
  double start[3];
  double velocity[3];
  double goal[3];
};

struct WorldFile {
  std::uint64_t n = 0, m = 0, seed = 0;
  double cell = 0, side = 0, dt = 0, max_speed = 0, sensing_range = 0, safety_distance = 0;
  std::vector<WorldFileUav> uavs;
};

namespace detail {
constexpr char kWorldMagic[8] = {'I', 'A', 'P', 'F', 'S', 'W', '0', '1'};
}

/// Writes `w` to `path`; false (and a message in `error`) when the file cannot be written whole.
inline bool write_world_file(const std::string& path, const WorldFile& w, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    error = "cannot open " + path + " for writing";
    return false;
  }
  const std::uint64_t ints[3] = {w.n, w.m, w.seed};
  const double reals[6] = {w.cell, w.side, w.dt, w.max_speed, w.sensing_range, w.safety_distance};
  bool ok = std::fwrite(detail::kWorldMagic, 1, 8, f) == 8 &&
            std::fwrite(ints, sizeof ints, 1, f) == 1 &&
            std::fwrite(reals, sizeof reals, 1, f) == 1;
  if (ok && !w.uavs.empty())
    ok = std::fwrite(w.uavs.data(), sizeof(WorldFileUav), w.uavs.size(), f) == w.uavs.size();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) error = "writing " + path + " failed";
  return ok;
}

/// Reads a file written by write_world_file(); false (and a message in `error`) when it is not
/// one, is truncated or has trailing bytes.
inline bool read_world_file(const std::string& path, WorldFile& w, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    error = "cannot open " + path;
    return false;
  }
  char magic[8];
  std::uint64_t ints[3];
  double reals[6];
  bool ok = std::fread(magic, 1, 8, f) == 8 && std::memcmp(magic, detail::kWorldMagic, 8) == 0 &&
            std::fread(ints, sizeof ints, 1, f) == 1 && std::fread(reals, sizeof reals, 1, f) == 1;
  if (!ok) {
    std::fclose(f);
    error = path + " is not a swarm world file (iapf_swarm_bench --export-world)";
    return false;
  }
  w.n = ints[0];
  w.m = ints[1];
  w.seed = ints[2];
  w.cell = reals[0];
  w.side = reals[1];
  w.dt = reals[2];
  w.max_speed = reals[3];
  w.sensing_range = reals[4];
  w.safety_distance = reals[5];
  if (w.n > (std::uint64_t(1) << 32)) {
    std::fclose(f);
    error = path + ": implausible UAV count";
    return false;
  }
  w.uavs.resize(static_cast<std::size_t>(w.n));
  ok = w.uavs.empty() || std::fread(w.uavs.data(), sizeof(WorldFileUav), w.uavs.size(), f) ==
                             w.uavs.size();
  const bool at_end = ok && std::fgetc(f) == EOF;
  std::fclose(f);
  if (!ok || !at_end) {
    error = path + ": truncated or trailing data (expected " + std::to_string(w.n) + " UAVs)";
    return false;
  }
  return true;
}

}  // namespace iapf_bench
