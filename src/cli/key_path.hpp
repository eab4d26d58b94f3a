// Key paths name a value of a scenario file the way iapf::validate() does and --set takes them:
// key(.key|[N])*, e.g. "controller.repulsive.d_min", "uavs[2].position", "graph.adjacency[1][0]".
#pragma once

#include <charconv>
#include <cstddef>
#include <string>
#include <vector>

namespace iapf::cli {

inline std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
inline std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}
/// The parent of a key path ("a.b[2]" -> "a.b" -> "a" -> "").
inline std::string parent_path(const std::string& path) {
  const std::size_t cut = path.find_last_of(".[");
  return cut == std::string::npos ? std::string() : path.substr(0, cut);
}
/// True when `path` is `base` or lies below it.
inline bool at_or_under(const std::string& path, const std::string& base) {
  if (base.empty()) return true;
  if (path.compare(0, base.size(), base) != 0) return false;
  return path.size() == base.size() || path[base.size()] == '.' || path[base.size()] == '[';
}
inline bool related(const std::string& a, const std::string& b) {
  return at_or_under(a, b) || at_or_under(b, a);
}

/// One step of a key path: a map key or a list index.
struct Segment {
  bool is_index = false;
  std::string key;
  std::size_t index = 0;
};

/// Splits a key path into its steps. false: `error` says what is malformed.
inline bool split_path(const std::string& path, std::vector<Segment>& out, std::string& error) {
  out.clear();
  std::size_t i = 0;
  const auto is_key_char = [](char c, bool first) {
    return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
           (!first && c >= '0' && c <= '9');
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) {
        error = "malformed index at '" + path.substr(i) + "' (expected [N])";
        return false;
      }
      Segment s;
      s.is_index = true;
      const char* b = path.data() + i + 1;
      const char* e = path.data() + close;
      const auto r = std::from_chars(b, e, s.index);
      if (r.ec != std::errc() || r.ptr != e) {
        error = "malformed index '" + path.substr(i, close - i + 1) + "' (expected [N], N >= 0)";
        return false;
      }
      out.push_back(s);
      i = close + 1;
      continue;
    }
    if (!out.empty()) {
      if (path[i] != '.') {
        error = "expected '.' or '[' after '" + path.substr(0, i) + "'";
        return false;
      }
      ++i;
    }
    const std::size_t start = i;
    while (i < path.size() && is_key_char(path[i], i == start)) ++i;
    if (i == start) {
      error = "expected a key name at position " + std::to_string(start + 1) + " of '" + path + "'";
      return false;
    }
    Segment s;
    s.key = path.substr(start, i - start);
    out.push_back(s);
  }
  if (out.empty()) {
    error = "empty key path";
    return false;
  }
  if (out.front().is_index) {
    error = "a key path starts with a key, not an index";
    return false;
  }
  return true;
}

}  // namespace iapf::cli
