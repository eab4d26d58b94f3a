// libFuzzer target: the CLI's YAML scenario loader (src/cli/scenario_yaml.cpp, yaml_reader.cpp,
// diagnostic.cpp; not main.cpp) on arbitrary bytes. load_scenario() promises never to throw and to
// turn every problem into a diagnostic; this checks that it neither crashes, hangs, leaks, trips a
// sanitizer, throws, nor returns a scenario that iapf::validate rejects without an error.
// Built and run by scripts/fuzz.sh; seed corpus in fuzz/corpus/scenario_loader/.
//
// Input format: the bytes are the scenario file, except that leading lines of the form
// "#set KEY.PATH=VALUE" are also passed as --set overrides (so the fuzzer reaches the override
// code too; they stay comments for the YAML parser).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../src/cli/scenario_yaml.hpp"

namespace {

const std::string& scratch_file() {
  static const std::string path = [] {
    char tmpl[] = "/tmp/iapf_fuzz_scenario_XXXXXX";
    const int fd = mkstemp(tmpl);
    if (fd < 0) std::abort();
    close(fd);
    return std::string(tmpl);
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<iapf::cli::Override> overrides;
  std::size_t pos = 0;
  while (text.compare(pos, 5, "#set ") == 0 && overrides.size() < 4) {
    const std::size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos + 5, end == std::string::npos ? end : end - pos - 5);
    iapf::cli::Override o;
    std::string error;
    if (iapf::cli::parse_override(line, o, error)) overrides.push_back(o);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  const std::string& path = scratch_file();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);

  const iapf::cli::LoadResult r = iapf::cli::load_scenario(path, overrides);
  if (r.errors.empty() && !iapf::validate(r.scenario).empty()) {
    std::fprintf(stderr, "load_scenario accepted a scenario that iapf::validate rejects\n");
    std::abort();
  }
  for (const auto& d : r.errors)
    if (d.message.empty()) {
      std::fprintf(stderr, "a diagnostic without a message\n");
      std::abort();
    }
  return 0;
}
