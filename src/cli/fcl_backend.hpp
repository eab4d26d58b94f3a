// The simulator's distance policy in iapf_sim and the Python module: the closed form, or FCL
// loaded only when a scenario asks for it (controller.distance_backend: fcl).
//
// Why: linking FCL (with octomap and libccd) made every iapf_sim start load and relocate ~9 MB of
// shared libraries, 8 of the ~11 ms of `iapf_sim --version` (docs/performance.md), though the
// default backend never calls it. iapf_sim is therefore linked without FCL; its FCL backend is
// a small module, libiapf_fcl_backend.so (fcl_module/), opened with dlopen by
// load_fcl_backend() before a simulator with the fcl backend is built. The Python module links
// FCL anyway and registers closest_surface_point_fcl directly (set_fcl_query).
#pragma once

#include <iapf/obstacles.hpp>
#include <iapf/sim/simulator.hpp>
#include <string>
#include <type_traits>

namespace iapf::cli {

/// x_op through FCL: *out = closest_surface_point_fcl(*o, *p). A plain function pointer, the
/// module's C entry point.
using FclQuery = void (*)(const Obstacle<double>* o, const Vec3<double>* p,
                          SurfacePoint<double>* out) noexcept;

/// The FCL query every CliDistance built afterwards uses (nullptr: none yet). Set once, before
/// any simulator is built: the simulator's threads read it without synchronisation.
void set_fcl_query(FclQuery query) noexcept;
FclQuery fcl_query() noexcept;

/// Opens the FCL backend module and registers its query (set_fcl_query); a second call after a
/// success does nothing. Searched: $IAPF_FCL_BACKEND (a path to the module) if set, else
/// libiapf_fcl_backend.so next to the running executable (the build tree), else in
/// <prefix>/<libdir>/iapf relative to it (an installed iapf_sim). Returns "" on success, else
/// what failed (the paths tried and dlerror()), for an error message.
std::string load_fcl_backend();

/// The distance policy of Sim: Distance{backend} as the simulator builds it. The fcl backend
/// calls the registered FclQuery; double only (the CLI and the Python module simulate in
/// double). Without a registered query it answers with the closed form (the same surface point
/// to rounding, both exact): iapf_sim and the Python module register one before building a
/// simulator with the fcl backend, so that never happens there.
struct CliDistance {
  DistanceBackend backend = DistanceBackend::closed_form;
  FclQuery query = nullptr;

  CliDistance() = default;
  explicit CliDistance(DistanceBackend b) noexcept
      : backend(b), query(b == DistanceBackend::fcl ? fcl_query() : nullptr) {}

  template <class S>
  SurfacePoint<S> closest(const Obstacle<S>& o, const Vec3<S>& p) const noexcept {
    if constexpr (std::is_same_v<S, double>) {
      if (query) {
        SurfacePoint<double> out;
        query(&o, &p, &out);
        return out;
      }
    }
    return closest_surface_point(o, p);
  }
};

/// The simulator iapf_sim and the Python module run.
using Sim = Simulator<double, CliDistance>;

}  // namespace iapf::cli
