// libiapf_fcl_backend.so: iapf_sim's FCL distance backend, opened only by a run whose scenario
// sets controller.distance_backend: fcl (fcl_backend.hpp says why). Two C entry points.
#include <iapf/fcl/distance.hpp>

#include "abi.hpp"

#define IAPF_FCL_EXPORT extern "C" __attribute__((visibility("default")))

IAPF_FCL_EXPORT const IapfFclBackendAbi* iapf_fcl_backend_abi() noexcept {
  static const IapfFclBackendAbi abi = iapf::cli::this_fcl_abi();
  return &abi;
}

IAPF_FCL_EXPORT void iapf_fcl_closest_surface_point(const iapf::Obstacle<double>* o,
                                                    const iapf::Vec3<double>* p,
                                                    iapf::SurfacePoint<double>* out) noexcept {
  *out = iapf::closest_surface_point_fcl(*o, *p);
}
