#include "diagnostic.hpp"

#include <cstdio>
#include <utility>
#include <vector>

#include "key_path.hpp"

namespace iapf::cli {

namespace {

/// One line of text: control characters (a multi-line key or string in the file) escaped.
std::string one_line(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}
}  // namespace

std::string format(const Diagnostic& d) {
  std::string s = d.where.source;
  if (d.where.line > 0)
    s += ":" + std::to_string(d.where.line) + ":" + std::to_string(d.where.column);
  s += ": error: ";
  if (!d.path.empty()) s += d.path + ": ";
  return one_line(s + d.message);
}

Diagnostic file_problem(const std::string& file, std::string message) {
  Diagnostic d;
  d.where.source = file;
  d.message = std::move(message);
  return d;
}

bool parse_override(const std::string& text, Override& out, std::string& error) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    error = "expected KEY.PATH=VALUE, e.g. controller.scales.length_unit=10, got '" + text + "'";
    return false;
  }
  Override o;
  o.path = text.substr(0, eq);
  o.value = text.substr(eq + 1);
  o.origin = "--set " + text;
  std::vector<Segment> segs;
  if (!split_path(o.path, segs, error)) {
    error = "bad key path '" + o.path + "': " + error;
    return false;
  }
  if (o.value.empty()) {
    error = "no value after '=' in '" + text + "'";
    return false;
  }
  out = std::move(o);
  return true;
}

}  // namespace iapf::cli
