#include "yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "text.hpp"

namespace iapf::cli {

namespace {

bool quoted(const YAML::Node& n) { return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"; }

std::string shorten(const std::string& s) { return s.size() <= 40 ? s : s.substr(0, 37) + "..."; }

/// A key that can be part of a key path: [A-Za-z_][A-Za-z0-9_]*.
bool plain_key(const std::string& k) {
  if (k.empty() || std::isdigit(static_cast<unsigned char>(k[0]))) return false;
  return std::all_of(k.begin(), k.end(), [](char c) {
    return c == '_' || std::isalnum(static_cast<unsigned char>(c));
  });
}

}  // namespace

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "an empty value";
  if (n.IsScalar()) {
    if (quoted(n)) return "the string \"" + shorten(n.Scalar()) + "\"";
    return "'" + shorten(n.Scalar()) + "'";
  }
  if (n.IsSequence())
    return "a list of " + std::to_string(n.size()) + (n.size() == 1 ? " item" : " items");
  if (n.IsMap()) return "a map";
  return "an unknown node";
}

namespace {

enum class NumberText { ok, not_a_number, out_of_range, too_small };

/// YAML 1.2 core-schema floats and ints: [-+]?(digits[.digits]|.digits)([eE][-+]?digits)?, .inf,
/// -.inf, .nan (any of the spellings .inf .Inf .INF). No hex, no "inf" without the dot. A finite
/// literal too large for a double is out of range (silently making it infinite would hide a typo).
NumberText parse_number_text(const std::string& s, double& out) {
  static const char* const inf[] = {".inf", ".Inf", ".INF"};
  static const char* const nan[] = {".nan", ".NaN", ".NAN"};
  std::string body = s;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.erase(0, 1);
  }
  for (const char* w : inf)
    if (body == w) {
      out = negative ? -std::numeric_limits<double>::infinity()
                     : std::numeric_limits<double>::infinity();
      return NumberText::ok;
    }
  for (const char* w : nan)
    if (s == w) {
      out = std::numeric_limits<double>::quiet_NaN();
      return NumberText::ok;
    }
  if (body.empty() || !(std::isdigit(static_cast<unsigned char>(body[0])) || body[0] == '.'))
    return NumberText::not_a_number;
  double v = 0;
  const char* b = body.data();
  const char* e = body.data() + body.size();
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ptr != e) return NumberText::not_a_number;
  if (r.ec == std::errc::result_out_of_range) {
    // Overflow, and underflow of a nonzero literal (1e-400 was silently read as 0, issue 13,
    // item 10; subnormals such as 5e-324 are in range and read as they are).
    bool nonzero_digit_before_exponent = false;
    for (char c : body) {
      if (c == 'e' || c == 'E') break;
      if (c >= '1' && c <= '9') nonzero_digit_before_exponent = true;
    }
    const std::size_t ex = body.find_first_of("eE");
    const bool huge = ex == std::string::npos || body[ex + 1] != '-';
    if (huge && nonzero_digit_before_exponent) return NumberText::out_of_range;
    if (nonzero_digit_before_exponent) return NumberText::too_small;
    v = 0;
  } else if (r.ec != std::errc()) {
    return NumberText::not_a_number;
  }
  out = negative ? -v : v;
  return NumberText::ok;
}

/// A tag of YAML's core schema, or none: the only tags a scenario may use. yaml-cpp gives "?" to
/// a plain scalar or untagged collection and "!" to a quoted scalar. Any other tag (!!binary,
/// !!timestamp, !local) was ignored, so a value meant as something else was read as text or a
/// number (issue 13, item 10).
bool core_schema_tag(const std::string& tag) {
  if (tag.empty() || tag == "?" || tag == "!") return true;
  static const char* const core[] = {"str", "int", "float", "bool", "null", "seq", "map"};
  const std::string prefix = "tag:yaml.org,2002:";
  if (tag.compare(0, prefix.size(), prefix) != 0) return false;
  for (const char* c : core)
    if (tag.compare(prefix.size(), std::string::npos, c) == 0) return true;
  return false;
}

/// "!!binary" for tag:yaml.org,2002:binary; other tags as written.
std::string tag_text(const std::string& tag) {
  const std::string prefix = "tag:yaml.org,2002:";
  return tag.compare(0, prefix.size(), prefix) == 0 ? "!!" + tag.substr(prefix.size()) : tag;
}

/// Records where each YAML document starts, and every tag outside the core schema (at most
/// kMaxTags of them); ignores everything else.
struct DocumentStarts : YAML::EventHandler {
  static constexpr std::size_t kMaxTags = 100;
  std::vector<YAML::Mark> marks;
  std::vector<std::pair<YAML::Mark, std::string>> bad_tags;
  void tagged(const YAML::Mark& m, const std::string& tag) {
    if (!core_schema_tag(tag) && bad_tags.size() < kMaxTags) bad_tags.emplace_back(m, tag);
  }
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark& m, const std::string& tag, YAML::anchor_t,
                const std::string&) override {
    tagged(m, tag);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string& tag, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    tagged(m, tag);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string& tag, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    tagged(m, tag);
  }
  void OnMapEnd() override {}
};

/// The documents' starts (at most 3: enough to tell "more than one") and the non-core tags of
/// `text`. Not YAML::LoadAll: yaml-cpp 0.7 loops forever (allocating) on some malformed input,
/// e.g. a line starting with ',' at the top level, returning the same empty document again and
/// again without consuming anything. Throws YAML::Exception on a syntax error.
DocumentStarts scan_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  for (int i = 0; i < 3 && parser.HandleNextDocument(starts); ++i) {
  }
  return starts;
}

const char* const kCoreTags = "a scenario uses YAML's core schema: no tag, or !!str, !!int, "
                              "!!float, !!bool, !!null, !!seq, !!map";

}  // namespace

bool YamlReader::load(YAML::Node& root) {
  std::error_code ec;
  if (std::filesystem::is_directory(file_, ec)) {
    add(file_problem(file_, "cannot read the scenario: it is a directory"));
    return false;
  }
  // Read at most kMaxScenarioBytes + 1 bytes, in blocks: /dev/zero, or random bytes through a
  // FIFO, were read until memory ran out (issue 13, item 9).
  std::FILE* in = std::fopen(file_.c_str(), "rb");
  if (!in) {
    add(file_problem(file_, std::string("cannot read the scenario: ") + std::strerror(errno)));
    return false;
  }
  std::string content;
  {
    char block[1 << 16];
    for (;;) {
      const std::size_t got = std::fread(block, 1, sizeof block, in);
      content.append(block, got);
      if (content.size() > kMaxScenarioBytes || got < sizeof block) break;
    }
    const bool failed = std::ferror(in) != 0;
    const int err = errno;
    std::fclose(in);
    if (failed) {
      add(file_problem(file_, std::string("cannot read the scenario: ") + std::strerror(err)));
      return false;
    }
  }
  if (content.size() > kMaxScenarioBytes) {
    add(file_problem(file_, "the scenario is larger than " +
                                std::to_string(kMaxScenarioBytes >> 20) +
                                " MiB, the limit (docs/scenario-format.md); nothing more was read"));
    return false;
  }
  // A NUL is no YAML character: yaml-cpp cut the value at it, silently (issue 13, item 10).
  if (const std::size_t nul = content.find('\0'); nul != std::string::npos) {
    const std::size_t line = 1 + static_cast<std::size_t>(
                                     std::count(content.begin(), content.begin() + nul, '\n'));
    const std::size_t bol = content.rfind('\n', nul);
    const std::size_t col = nul - (bol == std::string::npos ? 0 : bol + 1) + 1;
    add({{file_, static_cast<int>(line), static_cast<int>(col)}, "",
         "a NUL byte: a scenario file is text (is it a binary file?)"});
    return false;
  }
  std::ostringstream text;
  text << content;
  content.clear();
  content.shrink_to_fit();
  try {
    const DocumentStarts starts = scan_documents(text.str());  // one document, core tags
    if (starts.marks.size() > 1) {
      const YAML::Mark& a = starts.marks[0];
      const YAML::Mark& b = starts.marks[1];
      if (a.pos == b.pos) {  // the parser made no progress: it cannot read what is here
        const std::string& t = text.str();
        const char c = a.pos >= 0 && static_cast<std::size_t>(a.pos) < t.size() ? t[a.pos] : '?';
        add({mark_location(a), "", std::string("YAML syntax error: unexpected '") + c + "'"});
      } else {
        add({mark_location(b), "",
             "a scenario file holds one YAML document, found more (remove the '---' separator)"});
      }
      return false;
    }
    for (const auto& [mark, tag] : starts.bad_tags)
      add({mark_location(mark), "", "unsupported tag '" + tag_text(tag) + "' (" + kCoreTags + ")"});
    if (!starts.bad_tags.empty()) return false;
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    add({mark_location(e.mark), "", "YAML syntax error: " + e.msg});
    return false;
  }
  root_location_ = {file_, 1, 1};
  if (root.IsDefined() && !root.IsNull() && !root.Mark().is_null())
    root_location_ = mark_location(root.Mark());
  apply_overrides(root);
  return true;
}

SourceLocation YamlReader::mark_location(const YAML::Mark& m) const {
  if (m.is_null()) return {file_, 0, 0};
  return {file_, m.line + 1, m.column + 1};
}

void YamlReader::apply_overrides(YAML::Node& root) {
  for (const Override& o : overrides_) {
    const SourceLocation at{o.origin, 0, 0};
    std::vector<Segment> segs;
    std::string err;
    if (!split_path(o.path, segs, err)) {
      add({at, o.path, err});
      continue;
    }
    YAML::Node value;
    if (o.parse_value) {
      try {
        // One document, core-schema tags only, as in a file: YAML::Load() kept the first of
        // "1\n---\n2" and dropped the rest silently (issue 13, item 10).
        const DocumentStarts starts = scan_documents(o.value);
        if (starts.marks.size() > 1) {
          add({at, o.path, "the value '" + shorten(o.value) +
                               "' holds more than one YAML document (a '---' or '...' in it)"});
          continue;
        }
        if (!starts.bad_tags.empty()) {
          add({at, o.path, "the value '" + shorten(o.value) + "' has the unsupported tag '" +
                               tag_text(starts.bad_tags.front().second) + "' (" + kCoreTags +
                               ")"});
          continue;
        }
        value = YAML::Load(o.value);
      } catch (const YAML::Exception& e) {
        add({at, o.path, "the value '" + o.value + "' is not valid YAML: " + e.msg});
        continue;
      }
    } else {
      value = YAML::Node(o.value);
    }
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    YAML::Node cur;
    cur.reset(root);
    std::string so_far;
    bool ok = true;
    for (std::size_t k = 0; k < segs.size() && ok; ++k) {
      const Segment& s = segs[k];
      const bool last = k + 1 == segs.size();
      if (s.is_index) {
        if (!cur.IsSequence()) {
          add({at, so_far,
               "cannot index " + describe(cur) + " with [" + std::to_string(s.index) + "]"});
          ok = false;
          break;
        }
        if (s.index >= cur.size()) {
          add({at, so_far,
               "index [" + std::to_string(s.index) + "] is out of range: the list has " +
                   std::to_string(cur.size()) + (cur.size() == 1 ? " item" : " items")});
          ok = false;
          break;
        }
        so_far = index_path(so_far, s.index);
        if (last) {
          cur[s.index] = value;
        } else {
          YAML::Node next = cur[s.index];
          cur.reset(next);
        }
      } else {
        if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap()) {
          add({at, so_far,
               "is " + describe(cur) + ", not a map, so it has no key '" + s.key + "'"});
          ok = false;
          break;
        }
        so_far = child_path(so_far, s.key);
        if (last) {
          cur[s.key] = value;
        } else {
          YAML::Node next = cur[s.key];
          cur.reset(next);
        }
      }
    }
    if (ok) applied_.push_back(o);
  }
}

/// The override a path's value came from, if any (the last one given wins).
const Override* YamlReader::override_for(const std::string& path) const {
  for (auto it = applied_.rbegin(); it != applied_.rend(); ++it)
    if (at_or_under(path, it->path)) return &*it;
  return nullptr;
}

/// Records where the value at `path` is. `key`: the map key it was given under, if any (a null
/// value's own mark points past the key, at the next line).
void YamlReader::note(const std::string& path, const YAML::Node& value, const YAML::Node* key) {
  if (const Override* o = override_for(path)) {
    where_[path] = {o->origin, 0, 0};
    return;
  }
  const bool empty_value = !value.IsDefined() || value.IsNull();
  // A block map or list starts on the line after its key: "graph:" is where it is.
  const bool block_below_key =
      key && (value.IsMap() || value.IsSequence()) && value.Style() == YAML::EmitterStyle::Block &&
      !value.Mark().is_null() && !key->Mark().is_null() && value.Mark().line > key->Mark().line;
  if (key && (empty_value || block_below_key || value.Mark().is_null()) && !key->Mark().is_null()) {
    where_[path] = mark_location(key->Mark());
    return;
  }
  if (!value.Mark().is_null()) {
    where_[path] = mark_location(value.Mark());
    return;
  }
  // A node that an override created on the way to its key: blame that override.
  for (auto it = applied_.rbegin(); it != applied_.rend(); ++it)
    if (at_or_under(it->path, path)) {
      where_[path] = {it->origin, 0, 0};
      return;
    }
}

/// The location of `path`, or of its nearest ancestor that has one.
SourceLocation YamlReader::locate(std::string path) const {
  for (;;) {
    const auto it = where_.find(path);
    if (it != where_.end()) return it->second;
    if (path.empty()) return root_location_;
    path = parent_path(path);
  }
}

/// Remembered so that problems a caller finds later, caused by the default the value kept, can be
/// recognised (see failed()).
void YamlReader::fail(const std::string& path, const std::string& message) {
  add({locate(path), path, message});
  failed_.push_back(path);
}

YamlReader::Map YamlReader::open_map(const YAML::Node& n, const std::string& path,
                                     const std::vector<std::string>& keys) {
  Map m;
  m.path = path;
  if (!n.IsDefined() || n.IsNull()) {  // "controller:" with nothing under it: an empty map
    m.node = YAML::Node(YAML::NodeType::Map);
    m.ok = true;
    return m;
  }
  if (!n.IsMap()) {
    std::string msg = "expected a map";
    if (keys.size() <= 8) msg += " with keys " + join_alternatives(keys);
    fail(path, msg + ", got " + describe(n));
    return m;
  }
  m.node = n;
  m.ok = true;
  std::map<std::string, int> seen;
  for (const auto& kv : n) {
    const YAML::Node& key = kv.first;
    if (!key.IsScalar()) {
      add({key_location(path, key), path, "keys must be plain names, got " + describe(key)});
      failed_.push_back(path);
      continue;
    }
    const std::string k = key.Scalar();
    if (!plain_key(k)) {  // cannot be a schema key, and would make an unreadable path
      add({key_location(path, key), path,
           "unknown key '" + shorten(k) + "' (expected " + join_alternatives(keys) + ")"});
      failed_.push_back(path);
      continue;
    }
    const std::string kp = child_path(path, k);
    const auto dup = seen.find(k);
    if (dup != seen.end()) {
      add({key_location(kp, key), kp,
           "duplicate key (first given at line " + std::to_string(dup->second) + ")"});
      failed_.push_back(kp);
      continue;
    }
    seen[k] = key.Mark().is_null() ? 0 : key.Mark().line + 1;
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
      const std::string near = closest_match(k, keys);
      std::string msg = "unknown key";
      if (!near.empty()) {
        msg += " (did you mean '" + near + "'?)";
        const YAML::Node& cn = n;
        if (!cn[near].IsDefined())  // the intended key keeps its default: expect follow-ups
          failed_.push_back(child_path(path, near));
      } else {
        msg += " (expected " + join_alternatives(keys) + ")";
      }
      add({key_location(kp, key), kp, msg});
      failed_.push_back(kp);
      continue;
    }
    note(kp, kv.second, &key);
  }
  return m;
}

SourceLocation YamlReader::key_location(const std::string& path, const YAML::Node& key) const {
  if (const Override* o = override_for(path)) return {o->origin, 0, 0};
  // A key that an override created on the way to its own (--set nonsense.deep=2 makes
  // "nonsense"): blame that override, not the file's first line (issue 13, item 10).
  if (key.Mark().is_null())
    for (auto it = applied_.rbegin(); it != applied_.rend(); ++it)
      if (at_or_under(it->path, path)) return {it->origin, 0, 0};
  if (key.Mark().is_null()) return locate(parent_path(path));
  return mark_location(key.Mark());
}

bool YamlReader::has(const Map& m, const char* key) {
  const YAML::Node& n = m.node;
  return m.ok && n[key].IsDefined();
}
YAML::Node YamlReader::get(const Map& m, const char* key) {
  const YAML::Node& n = m.node;
  return n[key];
}
/// Reports a missing required key at the map that should hold it.
void YamlReader::missing(const Map& m, const char* key, const std::string& what) {
  fail(child_path(m.path, key), "required key missing (" + what + ")");
}

bool YamlReader::read_number(const YAML::Node& n, const std::string& path, double& out) {
  if (!n.IsDefined() || !n.IsScalar()) {
    fail(path, "expected a number, got " + describe(n));
    return false;
  }
  if (quoted(n)) {
    fail(path, "expected a number, got " + describe(n) + " (write numbers without quotes)");
    return false;
  }
  double v = 0;
  switch (parse_number_text(n.Scalar(), v)) {
    case NumberText::ok:
      break;
    case NumberText::out_of_range:
      fail(path, "expected a number, got " + describe(n) +
                     " (too large for a double; write .inf for infinity)");
      return false;
    case NumberText::too_small:
      fail(path, "expected a number, got " + describe(n) +
                     " (too small for a double, it would be read as 0; write 0 if you mean 0)");
      return false;
    case NumberText::not_a_number:
      fail(path, "expected a number, got " + describe(n));
      return false;
  }
  out = v;
  return true;
}

bool YamlReader::read_vec3(const YAML::Node& n, const std::string& path, Vec3<double>& out) {
  if (!n.IsDefined() || !n.IsSequence() || n.size() != 3) {
    fail(path, "expected a list of 3 numbers [x, y, z], got " + describe(n));
    return false;
  }
  Vec3<double> v;
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string p = index_path(path, i);
    note(p, n[i]);
    ok = read_number(n[i], p, v[static_cast<Eigen::Index>(i)]) && ok;
  }
  if (ok) out = v;
  return ok;
}

bool YamlReader::read_bool(const YAML::Node& n, const std::string& path, bool& out) {
  static const char* const yes[] = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const char* const no[] = {"false", "False", "FALSE", "no", "No",
                                   "NO",    "off",   "Off",   "OFF"};
  if (n.IsDefined() && n.IsScalar() && !quoted(n)) {
    for (const char* w : yes)
      if (n.Scalar() == w) return out = true, true;
    for (const char* w : no)
      if (n.Scalar() == w) return out = false, true;
  }
  fail(path, "expected true or false, got " + describe(n));
  return false;
}

bool YamlReader::read_string(const YAML::Node& n, const std::string& path, std::string& out) {
  if (!n.IsDefined() || !n.IsScalar() || n.Scalar().empty()) {
    fail(path, "expected a non-empty string, got " + describe(n));
    return false;
  }
  // summary.json is JSON, which is UTF-8: a Latin-1 name made it invalid (issue 13, item 7).
  const std::size_t bad = invalid_utf8_at(n.Scalar());
  if (bad != std::string::npos) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(n.Scalar()[bad]));
    fail(path, "expected UTF-8 text, got a byte " + std::string(byte) + " at offset " +
                   std::to_string(bad) + " that is not UTF-8 (save the file as UTF-8)");
    return false;
  }
  out = n.Scalar();
  return true;
}

// Optional keys of a map: read when present, keep the struct default otherwise.
void YamlReader::number(const Map& m, const char* key, double& out) {
  if (has(m, key)) read_number(get(m, key), child_path(m.path, key), out);
}
void YamlReader::vec3(const Map& m, const char* key, Vec3<double>& out) {
  if (has(m, key)) read_vec3(get(m, key), child_path(m.path, key), out);
}
void YamlReader::boolean(const Map& m, const char* key, bool& out) {
  if (has(m, key)) read_bool(get(m, key), child_path(m.path, key), out);
}
YamlReader::Map YamlReader::sub(const Map& m, const char* key,
                                const std::vector<std::string>& keys) {
  if (!has(m, key)) {
    Map empty;
    empty.node = YAML::Node(YAML::NodeType::Map);
    empty.path = child_path(m.path, key);
    empty.ok = false;  // nothing to read
    return empty;
  }
  return open_map(get(m, key), child_path(m.path, key), keys);
}

}  // namespace iapf::cli
