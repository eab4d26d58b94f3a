#include "fcl_backend.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <vector>

#include "fcl_module/abi.hpp"

namespace iapf::cli {
namespace {

FclQuery g_query = nullptr;

// The directory of the running executable ("" if unknown).
std::string executable_dir() {
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return "";
  std::string path(buf.data(), static_cast<std::size_t>(n));
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash);
}

}  // namespace

void set_fcl_query(FclQuery query) noexcept { g_query = query; }
FclQuery fcl_query() noexcept { return g_query; }

std::string load_fcl_backend() {
  if (g_query) return "";
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("IAPF_FCL_BACKEND"); env && *env) {
    candidates.emplace_back(env);  // explicit: nothing else is tried
  } else if (const std::string dir = executable_dir(); !dir.empty()) {
    candidates.push_back(dir + "/" IAPF_FCL_MODULE_NAME);
    candidates.push_back(dir + "/" IAPF_FCL_MODULE_FROM_BINDIR "/" IAPF_FCL_MODULE_NAME);
  }
  std::string tried;
  for (const std::string& path : candidates) {
    if (!tried.empty()) tried += "; ";
    ::dlerror();
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* e = ::dlerror();
      tried += e ? e : path + ": cannot open";
      continue;
    }
    using AbiFn = const IapfFclBackendAbi* (*)() noexcept;
    const auto abi = reinterpret_cast<AbiFn>(::dlsym(handle, "iapf_fcl_backend_abi"));
    const auto query =
        reinterpret_cast<FclQuery>(::dlsym(handle, "iapf_fcl_closest_surface_point"));
    if (!abi || !query) {
      tried += path + ": not an iapf FCL backend (missing entry points)";
      ::dlclose(handle);
      continue;
    }
    const IapfFclBackendAbi* theirs = abi();
    if (!theirs || !same_abi(*theirs, this_fcl_abi())) {
      tried += path + ": built for another iapf (version " +
               (theirs && theirs->version ? theirs->version : "?") +
               " or other type layouts; this is " IAPF_VERSION_STRING ")";
      ::dlclose(handle);
      continue;
    }
    g_query = query;  // the handle stays open for the process's lifetime
    return "";
  }
  return tried.empty() ? std::string("no path to look for " IAPF_FCL_MODULE_NAME) : tried;
}

}  // namespace iapf::cli
