// src/cli/number_format.hpp: the CSV tables' numbers are exactly std::to_chars(general, 9)'s
// (printf's "%.9g"), on random doubles of every kind and on the values where rounding to nine
// digits is hardest: next to ties, to powers of ten and to the edges of the fast path.
#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "number_format.hpp"

namespace {

std::string exact(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  return std::string(buf, r.ptr);
}

std::string fast(double v) {
  char buf[iapf::cli::kG9Chars];
  return std::string(buf, iapf::cli::format_g9(buf, v));
}

/// Compares the two on v and its 2k nearest neighbours; counts mismatches, keeps the first.
struct Comparison {
  std::size_t values = 0, mismatches = 0;
  std::string first;
  void check(double v) {
    ++values;
    const std::string want = exact(v), got = fast(v);
    if (want == got) return;
    if (mismatches++ == 0) {
      char bits[64];
      std::snprintf(bits, sizeof bits, "%a", v);
      first = std::string(bits) + ": to_chars '" + want + "', format_g9 '" + got + "'";
    }
  }
  void around(double v, int k) {
    double lo = v, hi = v;
    check(v);
    for (int i = 0; i < k; ++i) {
      lo = std::nextafter(lo, -std::numeric_limits<double>::infinity());
      hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
      check(lo);
      check(hi);
    }
  }
};

/// The double nearest to the decimal `text` (strtod rounds correctly).
double decimal(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

}  // namespace

TEST_CASE("format_g9 prints std::to_chars(general, 9)'s text for every kind of double",
          "[cli][number_format]") {
  std::mt19937_64 rng(20261221);
  Comparison c;
  // Every bit pattern is a double: all exponents, subnormals, zeros, infinities and NaNs.
  for (int i = 0; i < 400000; ++i) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    c.check(v);
  }
  // Log-uniform magnitudes over the fast path (1e-13 <= |v| < 1e30) and past both ends.
  std::uniform_real_distribution<double> decade(-16.0, 32.0);
  for (int i = 0; i < 400000; ++i) {
    const double v = std::pow(10.0, decade(rng));
    c.check(i % 2 ? v : -v);
  }
  // What a run writes: times k dt, small integers, positions and speeds in metres.
  for (int k = -20000; k <= 20000; ++k) {
    c.check(k);
    c.check(k * 0.05);
    c.check(k / 1000.0);
  }
  for (const double v : {0.0, -0.0, 1e-13, 1e30, std::nextafter(1e30, 0.0), 1e-5, 1e-4,
                         9.9999999e-5, 1e9, 999999999.0, 999999999.5, 1e8, 123456789.0, 0.1,
                         0.5, 2.5})
    c.around(v, 4);
  INFO(c.first);
  CHECK(c.values > 900000);
  CHECK(c.mismatches == 0);
}

TEST_CASE("format_g9 rounds to nine digits correctly next to every kind of tie",
          "[cli][number_format]") {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<long> nine(100000000L, 999999999L);
  Comparison c;
  for (int x = -16; x <= 31; ++x) {
    const std::string e = "e" + std::to_string(x);
    // Ties: d.dddddddd5 10^x, the value halfway between two nine-digit decimals, and its
    // neighbours: the exact value decides, and one rounding of the scaled value may not.
    for (int i = 0; i < 2000; ++i) {
      const std::string n = std::to_string(nine(rng));
      c.around(decimal(n.substr(0, 1) + "." + n.substr(1) + "5" + e), 3);
    }
    // Rounding up to the next power of ten (9.999999995 -> 10), powers of ten themselves, and
    // the decimal exponents where %g switches between fixed and scientific.
    c.around(decimal("9.999999995" + e), 8);
    c.around(decimal("9.9999999949" + e), 8);
    c.around(decimal("1" + e), 8);
    c.around(-decimal("1" + e), 8);
  }
  INFO(c.first);
  CHECK(c.values > 500000);
  CHECK(c.mismatches == 0);
}
