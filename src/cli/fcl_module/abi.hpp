// What the FCL backend module and its loader (fcl_backend.cpp) must agree on: the module is
// built with the same iapf headers as the program that opens it, and says so.
#pragma once

#include <cstddef>
#include <cstring>
#include <iapf/obstacles.hpp>
#include <iapf/version.hpp>

#ifndef IAPF_FCL_MODULE_NAME
#define IAPF_FCL_MODULE_NAME "libiapf_fcl_backend.so"
#endif
#ifndef IAPF_FCL_MODULE_FROM_BINDIR  // <libdir>/iapf relative to <bindir>, set by CMake
#define IAPF_FCL_MODULE_FROM_BINDIR "../lib/iapf"
#endif

extern "C" {
/// The library version and the layout of the types passed across: a module from another build
/// is refused instead of misreading them.
struct IapfFclBackendAbi {
  const char* version;
  std::size_t obstacle_size, vec3_size, surface_point_size;
};
}

namespace iapf::cli {

inline IapfFclBackendAbi this_fcl_abi() noexcept {
  return {IAPF_VERSION_STRING, sizeof(Obstacle<double>), sizeof(Vec3<double>),
          sizeof(SurfacePoint<double>)};
}

inline bool same_abi(const IapfFclBackendAbi& a, const IapfFclBackendAbi& b) noexcept {
  return a.version && b.version && std::strcmp(a.version, b.version) == 0 &&
         a.obstacle_size == b.obstacle_size &&
         a.vec3_size == b.vec3_size && a.surface_point_size == b.surface_point_size;
}

}  // namespace iapf::cli
