// iapf._core: the nanobind extension behind the Python package `iapf` (python/iapf/).
//
// Thin on purpose: the scenario is read by the CLI's loader (src/cli, target iapf_cli_io) with
// the same diagnostics, a run is recorded through the same row emitters as the CSV files
// (src/cli/rows.hpp) into columns that become numpy arrays, and summary.json comes from the same
// summary_json(). The Python layer (python/iapf/__init__.py) turns diagnostics into
// ScenarioError and columns into pandas DataFrames. Physics: none here.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <Python.h>

// numpy's C API, for step()'s fast path only (PyController::fast_view, new_vector3): reading an
// array's fields directly and numpy's own PyArray_SimpleNew cost ~3 ns and ~100 ns where the
// buffer protocol and a call of numpy.empty cost ~95 ns and ~300 ns (docs/python.md,
// "Performance"). Compiled against numpy >= 2 headers (pyproject.toml's build requirements) for
// numpy >= 1.22 at run time (the wheel then loads under numpy 1.x and 2.x).
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#define NPY_TARGET_VERSION NPY_1_22_API_VERSION
#include <numpy/arrayobject.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iapf/sim/simulator.hpp>
#include <iapf/version.hpp>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "diagnostic.hpp"
#include "fcl_backend.hpp"
#include "rows.hpp"
#include "scenario_yaml.hpp"
#include "summary.hpp"
#include "summary_json.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using iapf::cli::Column;
using iapf::cli::ColumnKind;

// ---- a table as columns --------------------------------------------------------------------

/// A Sink for rows.hpp that keeps every column as a vector of its kind (float64, int64, str).
/// A field of the wrong kind or a row of the wrong length is a bug in rows.hpp: flagged, and the
/// run raises instead of returning a shifted table.
class ColumnTable {
 public:
  template <std::size_t N>
  explicit ColumnTable(const std::array<Column, N>& cols) : cols_(cols.begin(), cols.end()) {
    for (const Column& c : cols_) {
      switch (c.kind) {
        case ColumnKind::real: slot_.push_back(real_.size()), real_.emplace_back(); break;
        case ColumnKind::integer: slot_.push_back(ints_.size()), ints_.emplace_back(); break;
        case ColumnKind::text: slot_.push_back(text_.size()), text_.emplace_back(); break;
      }
    }
  }
  void field(double v) {
    if (expect(ColumnKind::real)) real_[slot_[col_]].push_back(v);
    ++col_;
  }
  void field(long long v) {
    if (expect(ColumnKind::integer)) ints_[slot_[col_]].push_back(v);
    ++col_;
  }
  void field(std::string_view v) {
    if (expect(ColumnKind::text)) text_[slot_[col_]].emplace_back(v);
    ++col_;
  }
  void empty_field() { field(std::numeric_limits<double>::quiet_NaN()); }  // obstacles.height
  void end_row() {
    if (col_ != cols_.size()) broken_ = true;
    col_ = 0;
    ++rows_;
  }
  bool broken() const noexcept { return broken_; }
  std::size_t rows() const noexcept { return rows_; }

  /// {column name: numpy array (float64, int64) or list of str}, in the CSV's column order. The
  /// arrays own their data (moved out of this table).
  nb::dict to_python() {
    nb::dict d;
    for (std::size_t c = 0; c < cols_.size(); ++c) {
      const char* name = cols_[c].name;
      switch (cols_[c].kind) {
        case ColumnKind::real: d[name] = to_array(std::move(real_[slot_[c]])); break;
        case ColumnKind::integer: d[name] = to_array(std::move(ints_[slot_[c]])); break;
        case ColumnKind::text: d[name] = nb::cast(text_[slot_[c]]); break;
      }
    }
    return d;
  }

 private:
  bool expect(ColumnKind k) {
    if (col_ < cols_.size() && cols_[col_].kind == k) return true;
    broken_ = true;
    return false;
  }
  template <class T>
  static nb::object to_array(std::vector<T>&& v) {
    auto* heap = new std::vector<T>(std::move(v));
    nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
    const std::size_t shape[1] = {heap->size()};
    return nb::cast(nb::ndarray<nb::numpy, T, nb::ndim<1>>(heap->data(), 1, shape, owner));
  }

  std::vector<Column> cols_;
  std::vector<std::size_t> slot_;
  std::vector<std::vector<double>> real_;
  std::vector<std::vector<long long>> ints_;
  std::vector<std::vector<std::string>> text_;
  std::size_t col_ = 0, rows_ = 0;
  bool broken_ = false;
};

// ---- scenario --------------------------------------------------------------------------------

/// A validated scenario, as load_scenario() returned it (never invalid: load() gives either this
/// or diagnostics).
struct PyScenario {
  iapf::Scenario<double> sc;
  std::string file;
};

using DiagnosticTuple = std::tuple<std::string, int, int, std::string, std::string, std::string>;

/// (scenario or None, [(source, line, column, key path, message, formatted)]).
std::pair<nb::object, std::vector<DiagnosticTuple>> load(
    const std::string& file,
    const std::vector<std::tuple<std::string, std::string, std::string, bool>>& overrides) {
  std::vector<iapf::cli::Override> ov;
  for (const auto& [path, value, origin, parse] : overrides)
    ov.push_back({path, value, origin, parse});
  iapf::cli::LoadResult r;
  {
    nb::gil_scoped_release unlocked;  // a 64 MiB scenario takes a while to parse
    r = iapf::cli::load_scenario(file, ov);
  }
  std::vector<DiagnosticTuple> errors;
  for (const iapf::cli::Diagnostic& d : r.errors)
    errors.emplace_back(d.where.source, d.where.line, d.where.column, d.path, d.message,
                        iapf::cli::format(d));
  if (!errors.empty()) return {nb::none(), std::move(errors)};
  return {nb::cast(PyScenario{std::move(r.scenario), file}), std::move(errors)};
}

/// parse_override("KEY.PATH=VALUE") -> (path, value); ValueError with the CLI's message.
std::pair<std::string, std::string> parse_override(const std::string& text) {
  iapf::cli::Override o;
  std::string err;
  if (!iapf::cli::parse_override(text, o, err)) throw nb::value_error(err.c_str());
  return {o.path, o.value};
}

// ---- run -------------------------------------------------------------------------------------

/// Simulates `s` with the CLI's run loop (rows.hpp run_recorded) and returns
/// {"tables": {name: {column: array}}, "summary_json": str, "records": int, "steps": int,
///  "check_failures": [str], "wall_seconds": float}. The GIL is released while stepping; it is
/// taken back every few hundred steps to let a KeyboardInterrupt stop the run.
nb::dict run(const PyScenario& s, unsigned threads, const std::string& pairs,
             const std::vector<std::string>& tables, const std::string& file_label) {
  using namespace iapf::cli;
  PairsMode mode{};
  if (!parse_pairs_mode(pairs, mode))
    throw nb::value_error(("pairs: expected 'all', 'linked', 'none' or 'auto', got '" + pairs + "'")
                              .c_str());
  bool want[4] = {false, false, false, false};
  const char* names[4] = {"trajectories", "obstacles", "metrics", "pairs"};
  for (const std::string& t : tables) {
    bool known = false;
    for (int k = 0; k < 4; ++k)
      if (t == names[k]) want[k] = known = true;
    if (!known)
      throw nb::value_error(("tables: unknown table '" + t +
                             "' (expected trajectories, obstacles, metrics or pairs)")
                                .c_str());
  }
  iapf::SimulatorOptions options;
  options.threads = threads;
  std::unique_ptr<iapf::cli::Sim> sim;
  {
    nb::gil_scoped_release unlocked;
    sim = std::make_unique<iapf::cli::Sim>(s.sc, options);  // valid: load() checked it
  }
  ColumnTable traj(columns::trajectories), obst(columns::obstacles), metr(columns::metrics),
      pair(columns::pairs);
  std::size_t records = 0;
  bool interrupted = false;
  double wall = 0;
  {
    nb::gil_scoped_release unlocked;
    const std::size_t every = record_every(sim->scenario());
    std::size_t since_check = 0;
    const auto start = std::chrono::steady_clock::now();
    run_recorded(
        *sim, every,
        [&] {
          if (want[0]) trajectory_rows(*sim, traj);
          if (want[1]) obstacle_rows(*sim, records == 0, obst);
          if (want[2]) metrics_row(*sim, metr);
          if (want[3]) pair_rows(*sim, mode, pair);
          ++records;
        },
        [&] {
          if (++since_check < 256) return true;
          since_check = 0;
          nb::gil_scoped_acquire locked;
          interrupted = PyErr_CheckSignals() != 0;
          return !interrupted;
        },
        [] {});
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (interrupted) throw nb::python_error();  // KeyboardInterrupt, as raised by the handler
  for (ColumnTable* t : {&traj, &obst, &metr, &pair})
    if (t->broken()) throw std::logic_error("iapf._core: a table's row does not match its columns");
  nb::dict out, tabs;
  ColumnTable* all[4] = {&traj, &obst, &metr, &pair};
  for (int k = 0; k < 4; ++k)
    if (want[k]) tabs[names[k]] = all[k]->to_python();
  out["tables"] = tabs;
  out["summary_json"] = summary_json(*sim, file_label);
  out["records"] = records;
  out["steps"] = sim->step_count();
  out["check_failures"] = check_failures(*sim);
  out["wall_seconds"] = wall;
  return out;
}

// ---- controller ------------------------------------------------------------------------------

// ControllerParams<double> -> <float>, member by member. Structured bindings name every member:
// a member added to one of these structs is a compile error here, not a silently lost setting.
template <class T, class S>
iapf::ConsensusGains<T> cast(const iapf::ConsensusGains<S>& p) {
  const auto& [a, b, c] = p;
  return {T(a), T(b), T(c)};
}
template <class T, class S>
iapf::AttractiveParams<T> cast(const iapf::AttractiveParams<S>& p) {
  const auto& [a] = p;
  return {T(a)};
}
template <class T, class S>
iapf::RepulsiveParams<T> cast(const iapf::RepulsiveParams<S>& p) {
  const auto& [a, b, c, d] = p;
  return {T(a), T(b), T(c), d};
}
template <class T, class S>
iapf::InterUavParams<T> cast(const iapf::InterUavParams<S>& p) {
  const auto& [a, b, c, d] = p;
  return {T(a), T(b), c, d};
}
template <class T, class S>
iapf::ClassicApfParams<T> cast(const iapf::ClassicApfParams<S>& p) {
  const auto& [a, b, c] = p;
  return {T(a), T(b), T(c)};
}
template <class T, class S>
iapf::RobustParams<T> cast(const iapf::RobustParams<S>& p) {
  const auto& [a, b, c, d, e, f, g, h, i, j, k, l, m, n, o, q, r] = p;
  return {T(a), T(b), T(c), T(d), T(e), T(f), T(g), T(h), T(i),
          T(j), T(k), T(l), T(m), T(n), T(o), T(q), T(r)};
}
template <class T, class S>
iapf::FieldScales<T> cast(const iapf::FieldScales<S>& p) {
  const auto& [a, b, c, d] = p;
  return {T(a), T(b), T(c), T(d)};
}
template <class T, class S>
iapf::ControllerParams<T> cast(const iapf::ControllerParams<S>& p) {
  const auto& [alg, gains, att, rep, inter, classic, robust, scales, surface, uw, ud, damping,
               max_acc, timeout, future, extrapolate] = p;
  return {alg,      cast<T>(gains),   cast<T>(att),    cast<T>(rep), cast<T>(inter),
          cast<T>(classic), cast<T>(robust), cast<T>(scales), surface, T(uw),
          T(ud),    T(damping),       T(max_acc),      T(timeout),   T(future),
          extrapolate};
}
template <class T, class S>
iapf::UavSetup<T> cast(const iapf::UavSetup<S>& u) {
  iapf::UavSetup<T> o;
  o.id = u.id;
  o.target = u.target.template cast<T>();
  o.formation_offset = u.formation_offset.template cast<T>();
  o.expected_velocity = u.expected_velocity.template cast<T>();
  for (const iapf::Link<S>& l : u.links)
    o.links.push_back({l.neighbour, T(l.weight), T(l.expected_distance)});
  return o;
}

// sender, stamp, x y z, vx vy vz, ox oy oz, evx evy evz
constexpr std::size_t kMessageColumns = 14;
constexpr std::size_t kSensedColumns = 8;    // id, x y z, vx vy vz, velocity_known
constexpr std::size_t kObstacleColumns = 10;  // shape, x y z, radius, height, vx vy vz, (unused)

/// A numpy array (or anything with the buffer protocol) read as a C-contiguous block of S: taken
/// as it is when its format, order and dimensions fit (one PyObject_GetBuffer, cheaper than
/// nanobind's general ndarray conversion), else converted once with
/// numpy.ascontiguousarray(x, dtype). Shape mismatches raise ValueError naming the argument.
/// time_steps() reads its input with it, and step() everything its fast path
/// (PyController::fast_view) does not take.
template <class S>
class Buffer {
 public:
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  /// cols 0: a vector of `rows` values; else (any rows, cols). writable: `out` (no conversion).
  Buffer(nb::handle h, const char* what, Py_ssize_t rows, Py_ssize_t cols, bool writable = false) {
    if (!h.is_valid() || h.is_none()) return;
    if (take(h, rows, cols, writable)) return;
    release();
    if (writable)
      throw nb::type_error((std::string(what) + ": expected a writable C-contiguous " +
                            dtype_name() + " array of shape (3,)")
                               .c_str());
    converted_ = nb::module_::import_("numpy").attr("ascontiguousarray")(h, dtype_name());
    if (take(converted_, rows, cols, false)) return;
    std::string got = "(";
    for (int d = 0; d < view_.ndim; ++d)
      got += (d ? ", " : "") + std::to_string(view_.shape[d]);
    if (view_.ndim == 1) got += ",";
    got += ")";
    release();
    throw nb::value_error((std::string(what) + ": expected an array of shape " +
                           (cols ? "(k, " + std::to_string(cols) + ")"
                                 : "(" + std::to_string(rows) + ",)") +
                           ", got " + got)
                              .c_str());
  }
  ~Buffer() { release(); }
  S* data() const noexcept { return data_; }
  std::size_t rows() const noexcept { return rows_; }

 private:
  static const char* dtype_name() { return std::is_same_v<S, float> ? "float32" : "float64"; }
  static bool format_ok(const char* f) {
    if (!f) return false;
    if (*f == '@' || *f == '=' || *f == '<') ++f;  // native, standard or little-endian order
    return f[0] == (std::is_same_v<S, float> ? 'f' : 'd') && f[1] == '\0';
  }
  bool take(nb::handle h, Py_ssize_t rows, Py_ssize_t cols, bool writable) {
    const int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(h.ptr(), &view_, flags) != 0) {
      PyErr_Clear();
      view_.ndim = 0;
      return false;
    }
    held_ = true;
    const bool shape_ok =
        cols == 0 ? view_.ndim == 1 && view_.shape[0] == rows
                  : (view_.ndim == 2 && view_.shape[1] == cols) ||
                        (view_.ndim == 1 && view_.shape[0] == 0);  // an empty list of rows
    if (!format_ok(view_.format)) {
      release();
      return false;
    }
    if (!shape_ok) return false;  // kept for the message; released by the caller
    data_ = static_cast<S*>(view_.buf);
    rows_ = cols == 0 ? 1 : (view_.ndim == 2 ? static_cast<std::size_t>(view_.shape[0]) : 0);
    return true;
  }
  void release() noexcept {
    if (held_) PyBuffer_Release(&view_);
    held_ = false;
  }

  Py_buffer view_{};
  bool held_ = false;
  nb::object converted_;
  S* data_ = nullptr;
  std::size_t rows_ = 0;
};

/// One UAV's controller for Python: the simulator's controller type (the scenario's distance
/// backend), its robust-algorithm memory, and input buffers that grow once and are then reused.
template <class S>
class PyController {
 public:
  PyController(const PyScenario& s, int uav)
      : ctl_(make(s, uav)) {}

  nb::object step_py(S t, nb::handle state, nb::handle messages, nb::handle sensed,
                     nb::handle obstacles, nb::handle out) {
    // The common case first: numpy arrays of this dtype in C order (or None), read in place.
    Rows st, ms, se, ob, o3;
    if (fast_view(state, 6, 0, false, st) && fast_view(messages, 0, kMessageColumns, false, ms) &&
        fast_view(sensed, 0, kSensedColumns, false, se) &&
        fast_view(obstacles, 0, kObstacleColumns, false, ob) && fast_view(out, 3, 0, true, o3) &&
        st.data)
      return finish(t, st, ms, se, ob, o3.data);
    // Anything else: the buffer protocol, conversions and the error messages.
    const Buffer<S> bst(state, "state", 6, 0), bms(messages, "messages", 0, kMessageColumns),
        bse(sensed, "sensed", 0, kSensedColumns), bob(obstacles, "obstacles", 0, kObstacleColumns),
        bo3(out, "out", 3, 0, true);
    if (!bst.data()) throw nb::type_error("state: expected an array [x, y, z, vx, vy, vz]");
    return finish(t, {bst.data(), 1}, {bms.data(), bms.rows()}, {bse.data(), bse.rows()},
                  {bob.data(), bob.rows()}, bo3.data());
  }

 private:
  static constexpr int kNpyType = std::is_same_v<S, float> ? NPY_FLOAT : NPY_DOUBLE;
  struct Rows {
    S* data = nullptr;
    std::size_t rows = 0;
  };

  /// step()'s fast path: `h` is None (no rows) or exactly a numpy.ndarray of S in native byte
  /// order, aligned, C-contiguous (and writeable if asked) of shape (rows,) (cols 0) or
  /// (any, cols). Its data is then read in place: no buffer export, no allocation, no Python
  /// code run. False for anything else, which then takes the general path (Buffer).
  static bool fast_view(nb::handle h, npy_intp rows, npy_intp cols, bool writable, Rows& r) {
    PyObject* o = h.ptr();
    if (o == Py_None) return true;
    if (!PyArray_CheckExact(o)) return false;
    auto* a = reinterpret_cast<PyArrayObject*>(o);
    const int need = writable ? NPY_ARRAY_CARRAY : NPY_ARRAY_CARRAY_RO;
    if (PyArray_TYPE(a) != kNpyType || (PyArray_FLAGS(a) & need) != need ||
        !PyArray_ISNOTSWAPPED(a))
      return false;
    if (cols == 0 ? PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != rows
                  : PyArray_NDIM(a) != 2 || PyArray_DIM(a, 1) != cols)
      return false;
    r.data = static_cast<S*>(PyArray_DATA(a));
    r.rows = cols == 0 ? 1 : static_cast<std::size_t>(PyArray_DIM(a, 0));
    return true;
  }

  /// The step on validated row blocks; u into `out` (returns None) or a new array.
  nb::object finish(S t, Rows st, Rows ms, Rows se, Rows ob, S* out) {
    fill_raw(t, st.data, ms.data, ms.rows, se.data, se.rows, ob.data, ob.rows);
    last_ = ctl_.step(in_, memory_);
    const iapf::ControlOutput<S>& o = last_;
    if (out) {  // written in place; returning it would wrap it anew (an allocation)
      for (int i = 0; i < 3; ++i) out[i] = o.acceleration[i];
      return nb::none();
    }
    return new_vector3(o.acceleration);
  }

 public:
  /// A new numpy array (3,) holding v, made by numpy's C API (PyArray_SimpleNew: ~0.1 µs, a
  /// third of calling numpy.empty and a seventh of exporting an nb::ndarray).
  static nb::object new_vector3(const iapf::Vec3<S>& v) {
    npy_intp shape[1] = {3};
    PyObject* a = PyArray_SimpleNew(1, shape, kNpyType);
    if (!a) throw nb::python_error();
    S* p = static_cast<S*>(PyArray_DATA(reinterpret_cast<PyArrayObject*>(a)));
    for (int i = 0; i < 3; ++i) p[i] = v[i];
    return nb::steal(a);
  }

  /// Seconds per step of `n` C++ steps on one converted input: the reference the Python call's
  /// overhead is measured against (bench/python_step.py).
  double time_steps(S t, nb::handle state, nb::handle messages, nb::handle sensed,
                    nb::handle obstacles, std::size_t n) {
    {
      const Buffer<S> st(state, "state", 6, 0), ms(messages, "messages", 0, kMessageColumns),
          se(sensed, "sensed", 0, kSensedColumns),
          ob(obstacles, "obstacles", 0, kObstacleColumns);
      if (!st.data()) throw nb::type_error("state: expected an array [x, y, z, vx, vy, vz]");
      fill_raw(t, st.data(), ms.data(), ms.rows(), se.data(), se.rows(), ob.data(), ob.rows());
    }
    nb::gil_scoped_release unlocked;
    S sink = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < n; ++k) {
      last_ = ctl_.step(in_, memory_);
      sink += last_.acceleration[0];
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    volatile S keep = sink;
    (void)keep;
    return n ? s / static_cast<double>(n) : 0.0;
  }

  nb::dict last_output() const {
    const auto v = [](const iapf::Vec3<S>& x) {
      S* heap = new S[3]{x[0], x[1], x[2]};
      nb::capsule owner(heap, [](void* p) noexcept { delete[] static_cast<S*>(p); });
      return nb::cast(nb::ndarray<nb::numpy, S, nb::shape<3>>(heap, {3}, owner));
    };
    nb::dict d;
    d["acceleration"] = v(last_.acceleration);
    d["consensus"] = v(last_.consensus);
    d["attractive"] = v(last_.attractive);
    d["repulsive"] = v(last_.repulsive);
    d["inter_uav"] = v(last_.inter_uav);
    d["barrier"] = last_.barrier;
    d["invalid_state"] = last_.invalid_state;
    d["isolated"] = last_.isolated;
    d["messages_used"] = last_.messages_used;
    d["messages_ignored"] = last_.messages_ignored;
    d["messages_unlinked"] = last_.messages_unlinked;
    d["messages_invalid"] = last_.messages_invalid;
    d["messages_stale"] = last_.messages_stale;
    d["messages_future"] = last_.messages_future;
    d["messages_duplicate"] = last_.messages_duplicate;
    return d;
  }

  void reset() { memory_ = iapf::EscapeMemory<S>(); }
  int id() const { return ctl_.setup().id; }
  std::vector<int> neighbours() const {
    std::vector<int> ids;
    for (const auto& l : ctl_.setup().links) ids.push_back(l.neighbour);
    return ids;
  }
  std::string algorithm() const { return iapf::to_string(ctl_.params().algorithm); }
  double max_acceleration() const {
    return double(iapf::effective_max_acceleration(ctl_.params()));
  }

 private:
  static iapf::SimController<S> make(const PyScenario& s, int uav) {
    const std::size_t n = s.sc.size();
    if (uav < 1 || static_cast<std::size_t>(uav) > n)
      throw nb::index_error(("uav: expected a UAV id from 1 to " + std::to_string(n) + ", got " +
                             std::to_string(uav))
                                .c_str());
    const iapf::UavSetup<double> setup = iapf::make_setup(s.sc, static_cast<std::size_t>(uav - 1));
    return iapf::SimController<S>(cast<S>(s.sc.controller), cast<S>(setup),
                                  iapf::SelectableDistance{s.sc.distance_backend});
  }

  /// The input from row-major buffers (the layouts of step()'s arrays). Each row is written
  /// into its slot of the kept vectors (sized once, then reused) as one aggregate, so a member
  /// not named here gets its default, as a new struct would.
  void fill_raw(S t, const S* state, const S* messages, std::size_t k, const S* sensed,
                std::size_t m, const S* obstacles, std::size_t o) {
    const auto v3 = [](const S* p) { return iapf::Vec3<S>(p[0], p[1], p[2]); };
    for (std::size_t r = 0; r < o; ++r) {
      const S shape = obstacles[r * kObstacleColumns];
      if (!(shape == S(0) || shape == S(1) || shape == S(2))) bad_shape(r);
    }
    // Ids become int: a NaN, an infinity or a value beyond int's range has no conversion (it
    // is undefined behaviour in C++), so it is an error before anything is written.
    for (std::size_t r = 0; r < k; ++r) check_id("messages", r, messages[r * kMessageColumns]);
    for (std::size_t r = 0; r < m; ++r) check_id("sensed", r, sensed[r * kSensedColumns]);
    in_.time = t;
    in_.self.position = v3(state);
    in_.self.velocity = v3(state + 3);
    iapf::NeighbourMessage<S>* msg = sized(inbox_, k);
    const S* p = messages;
    for (std::size_t r = 0; r < k; ++r, p += kMessageColumns)
      msg[r] = {static_cast<int>(p[0]), p[1], {v3(p + 2), v3(p + 5)}, v3(p + 8), v3(p + 11)};
    iapf::SensedUav<S>* sen = sized(sensed_, m);
    p = sensed;
    for (std::size_t r = 0; r < m; ++r, p += kSensedColumns)
      sen[r] = {static_cast<int>(p[0]), v3(p + 1), v3(p + 4), p[7] != S(0)};
    iapf::Obstacle<S>* obs = sized(obstacles_, o);
    p = obstacles;
    for (std::size_t r = 0; r < o; ++r, p += kObstacleColumns)
      obs[r] = {static_cast<iapf::ObstacleShape>(static_cast<int>(p[0])), v3(p + 1), p[4], p[5],
                v3(p + 6)};
    in_.messages = iapf::Span<const iapf::NeighbourMessage<S>>(msg, k);
    in_.sensed_uavs = iapf::Span<const iapf::SensedUav<S>>(sen, m);
    in_.obstacles = iapf::Span<const iapf::Obstacle<S>>(obs, o);
  }
  template <class T>
  static T* sized(std::vector<T>& v, std::size_t n) {
    if (v.size() != n) v.resize(n);
    return v.data();
  }
  static void check_id(const char* table, std::size_t r, S id) {
    // Both bounds exactly representable in float and double; truncation toward zero as before.
    if (id > S(-2147483648.0) && id < S(2147483520.0)) return;
    throw nb::value_error((std::string(table) + "[" + std::to_string(r) +
                           "][0]: expected a UAV id (an integer in int's range), got " +
                           std::to_string(static_cast<double>(id)))
                              .c_str());
  }
  [[noreturn]] static void bad_shape(std::size_t r) {
    throw nb::value_error(("obstacles[" + std::to_string(r) +
                           "][0]: expected a shape code 0 (sphere), 1 (cylinder) or 2 "
                           "(hemisphere)")
                              .c_str());
  }

  /// A zero-filled numpy array (numpy.zeros, so numpy owns the memory); `data` receives its
  /// pointer, valid while the array lives (this object keeps a reference).
  static nb::object owned_array(std::size_t rows, std::size_t cols, S*& data) {
    nb::module_ np = nb::module_::import_("numpy");
    const char* dtype = std::is_same_v<S, float> ? "float32" : "float64";
    nb::object arr = cols ? np.attr("zeros")(nb::make_tuple(rows, cols), dtype)
                          : np.attr("zeros")(rows, dtype);
    data = nb::cast<nb::ndarray<S, nb::c_contig, nb::device::cpu>>(arr).data();
    return arr;
  }

 public:
  /// (Re)allocates the in-place buffers: state (6,), u (3,), messages (k, 14), sensed (m, 8),
  /// obstacles (o, 10). Arrays handed out before stay valid (they own their memory) but are no
  /// longer read.
  void reserve(std::size_t k, std::size_t m, std::size_t o) {
    state_obj_ = owned_array(6, 0, state_buf_);
    u_obj_ = owned_array(3, 0, u_buf_);
    messages_obj_ = owned_array(k, kMessageColumns, messages_buf_);
    sensed_obj_ = owned_array(m, kSensedColumns, sensed_buf_);
    obstacles_obj_ = owned_array(o, kObstacleColumns, obstacles_buf_);
    cap_[0] = k, cap_[1] = m, cap_[2] = o;
  }
  nb::object state_buffer() { return ensure(), state_obj_; }
  nb::object u_buffer() { return ensure(), u_obj_; }
  nb::object messages_buffer() { return ensure(), messages_obj_; }
  nb::object sensed_buffer() { return ensure(), sensed_obj_; }
  nb::object obstacles_buffer() { return ensure(), obstacles_obj_; }

  /// step() on the in-place buffers: the first k rows of messages, m of sensed, o of
  /// obstacles; u is written into the u buffer, which is returned (the same array every time).
  nb::object step_buffers(S t, std::size_t k, std::size_t m, std::size_t o) {
    ensure();
    if (k > cap_[0] || m > cap_[1] || o > cap_[2])
      throw nb::value_error(("step_buffers: " + std::to_string(k) + " messages, " +
                             std::to_string(m) + " sensed, " + std::to_string(o) +
                             " obstacles, but the buffers hold " + std::to_string(cap_[0]) +
                             ", " + std::to_string(cap_[1]) + ", " + std::to_string(cap_[2]) +
                             " (reserve() more)")
                                .c_str());
    fill_raw(t, state_buf_, messages_buf_, k, sensed_buf_, m, obstacles_buf_, o);
    last_ = ctl_.step(in_, memory_);
    for (int i = 0; i < 3; ++i) u_buf_[i] = last_.acceleration[i];
    return u_obj_;
  }

 private:
  void ensure() {
    if (!state_buf_) reserve(0, 0, 0);
  }

  nb::object state_obj_, u_obj_, messages_obj_, sensed_obj_, obstacles_obj_;
  S* state_buf_ = nullptr;
  S* u_buf_ = nullptr;
  S* messages_buf_ = nullptr;
  S* sensed_buf_ = nullptr;
  S* obstacles_buf_ = nullptr;
  std::size_t cap_[3] = {0, 0, 0};

  iapf::SimController<S> ctl_;
  iapf::EscapeMemory<S> memory_;
  iapf::ControlInput<S> in_;
  iapf::ControlOutput<S> last_;
  std::vector<iapf::NeighbourMessage<S>> inbox_;
  std::vector<iapf::SensedUav<S>> sensed_;
  std::vector<iapf::Obstacle<S>> obstacles_;
};

template <class S>
void bind_controller(nb::module_& m, const char* name, const char* dtype) {
  using C = PyController<S>;
  const std::string doc =
      std::string("One UAV's on-board controller in ") + dtype +
      " (iapf::Controller, the scenario's algorithm, parameters and distance backend).\n\n"
      "Built from a validated Scenario and a UAV id (1-based). step() takes numpy arrays of " +
      dtype + "; other dtypes are converted (a copy).";
  nb::class_<C>(m, name, doc.c_str())
      .def(nb::init<const PyScenario&, int>(), "scenario"_a, "uav"_a,
           "The controller of UAV `uav` (1-based id) of `scenario`.")
      .def("step", &C::step_py, "t"_a, "state"_a, "messages"_a.none() = nb::none(),
           "sensed"_a.none() = nb::none(), "obstacles"_a.none() = nb::none(),
           "out"_a.none() = nb::none(),
           "One control step (Eq. 27, or the scenario's algorithm): returns u [m/s^2], "
           "shape (3,).\n\n"
           "t: the UAV's time [s]. state: [x, y, z, vx, vy, vz].\n"
           "messages: (k, 14) rows [sender id, stamp, x, y, z, vx, vy, vz, ox, oy, oz, evx, evy, "
           "evz] (the neighbour's state, formation offset and expected velocity).\n"
           "sensed: (m, 8) rows [id, x, y, z, vx, vy, vz, velocity_known].\n"
           "obstacles: (o, 10) rows [shape (0 sphere, 1 cylinder, 2 hemisphere), x, y, z, "
           "radius, height, vx, vy, vz, 0].\n"
           "out: an optional array of shape (3,) and the controller's dtype to write u into; "
           "step() then returns None (no allocation).")
      .def("reserve", &C::reserve, "messages"_a = 0, "sensed"_a = 0, "obstacles"_a = 0,
           "Allocates the in-place buffers (state, u, messages, sensed, obstacles) for up to "
           "this many rows; arrays taken before keep their memory but are no longer read.")
      .def_prop_ro("state", &C::state_buffer, "In-place buffer (6,): [x, y, z, vx, vy, vz].")
      .def_prop_ro("u", &C::u_buffer, "In-place buffer (3,): step_buffers() writes u here.")
      .def_prop_ro("messages", &C::messages_buffer, "In-place buffer (k, 14) of messages.")
      .def_prop_ro("sensed", &C::sensed_buffer, "In-place buffer (m, 8) of sensed UAVs.")
      .def_prop_ro("obstacles", &C::obstacles_buffer, "In-place buffer (o, 10) of obstacles.")
      .def("step_buffers", &C::step_buffers, "t"_a, "messages"_a = 0, "sensed"_a = 0,
           "obstacles"_a = 0,
           "step() on the in-place buffers, reading the first `messages`, `sensed` and "
           "`obstacles` rows: no conversion, no allocation. Returns the `u` buffer (the same "
           "array every call).")
      .def("time_steps", &C::time_steps, "t"_a, "state"_a, "messages"_a.none() = nb::none(),
           "sensed"_a.none() = nb::none(), "obstacles"_a.none() = nb::none(), "n"_a = 100000,
           "Seconds per step of n steps of the same input inside C++ (the benchmark's "
           "reference for the Python call overhead).")
      .def("last_output", &C::last_output,
           "The last step's ControlOutput as a dict: acceleration, consensus, attractive, "
           "repulsive, inter_uav (arrays), barrier, isolated, invalid_state and the message "
           "counts.")
      .def("reset", &C::reset, "Forgets the robust algorithm's escape memory.")
      .def_prop_ro("id", &C::id, "The UAV id (1-based).")
      .def_prop_ro("neighbours", &C::neighbours, "Ids of the UAVs it receives from (a_ij > 0).")
      .def_prop_ro("algorithm", &C::algorithm, "The algorithm's name (A1..A4 or robust).")
      .def_prop_ro("max_acceleration", &C::max_acceleration,
                   "The output's magnitude limit [m/s^2].");
}

}  // namespace

NB_MODULE(_core, m) {
  // The module links FCL (its Controller uses SelectableDistance): the simulator's fcl backend
  // calls it directly, without iapf_sim's dlopen'ed module (src/cli/fcl_backend.hpp).
  iapf::cli::set_fcl_query([](const iapf::Obstacle<double>* o, const iapf::Vec3<double>* p,
                              iapf::SurfacePoint<double>* out) noexcept {
    *out = iapf::closest_surface_point_fcl(*o, *p);
  });
  // numpy's C API table (step()'s fast path); numpy is imported here, as by the package.
  if (_import_array() < 0) throw nb::python_error();
  m.doc() = "iapf's C++ core: scenario loading (the CLI's loader), simulation, controllers.";
  m.attr("__version__") = IAPF_VERSION_STRING;
  m.attr("MESSAGE_COLUMNS") = kMessageColumns;
  m.attr("SENSED_COLUMNS") = kSensedColumns;
  m.attr("OBSTACLE_COLUMNS") = kObstacleColumns;

  nb::class_<PyScenario>(m, "Scenario", "A validated scenario (from load()).")
      .def_prop_ro("name", [](const PyScenario& s) { return s.sc.name; }, "Its `name`.")
      .def_prop_ro("file", [](const PyScenario& s) { return s.file; }, "The file it was read from.")
      .def_prop_ro("uav_count", [](const PyScenario& s) { return s.sc.size(); }, "Number of UAVs.")
      .def_prop_ro("obstacle_count", [](const PyScenario& s) { return s.sc.obstacles.size(); },
                   "Number of obstacles.")
      .def_prop_ro("dt", [](const PyScenario& s) { return s.sc.dt; }, "time.dt [s].")
      .def_prop_ro("duration", [](const PyScenario& s) { return s.sc.duration; },
                   "time.duration [s].")
      .def_prop_ro("record_interval", [](const PyScenario& s) { return s.sc.record_interval; },
                   "time.record_interval [s].")
      .def_prop_ro("algorithm",
                   [](const PyScenario& s) {
                     return std::string(iapf::to_string(s.sc.controller.algorithm));
                   },
                   "The algorithm (A1, A2, A3, A4 or robust).");

  m.def("uavs", [](const PyScenario& s) {
        const auto v = [](const iapf::Vec3<double>& x) {
          double* heap = new double[3]{x[0], x[1], x[2]};
          nb::capsule owner(heap, [](void* p) noexcept { delete[] static_cast<double*>(p); });
          return nb::cast(nb::ndarray<nb::numpy, double, nb::shape<3>>(heap, {3}, owner));
        };
        nb::list out;
        for (std::size_t k = 0; k < s.sc.size(); ++k) {
          const iapf::UavSpec<double>& u = s.sc.uavs[k];
          nb::dict d;
          d["id"] = k + 1;
          d["position"] = v(u.start.position);
          d["velocity"] = v(u.start.velocity);
          d["target"] = v(u.target);
          d["formation_offset"] = v(u.formation_offset);
          d["expected_velocity"] = v(u.expected_velocity);
          out.append(d);
        }
        return out;
      }, "scenario"_a,
        "Every UAV's id, start position and velocity, target, formation offset and expected "
        "velocity (numpy arrays).");
  m.def("load", &load, "file"_a, "overrides"_a,
        "Reads, overrides, converts and validates like iapf_sim. Returns (Scenario, []) or "
        "(None, [(source, line, column, key_path, message, formatted), ...]).");
  m.def("parse_override", &parse_override, "text"_a,
        "Parses 'KEY.PATH=VALUE' as iapf_sim --set does: (path, value); ValueError otherwise.");
  m.def("run", &run, "scenario"_a, "threads"_a, "pairs"_a, "tables"_a, "file_label"_a,
        "Simulates with the CLI's run loop, the GIL released; returns the tables as columns, "
        "summary.json's text, the counts and the --check failures.");

  bind_controller<double>(m, "Controller64", "float64");
  bind_controller<float>(m, "Controller32", "float32");
}
