// Numbers as the CSV tables print them: 9 significant digits, exactly printf's "%.9g".
#pragma once

namespace iapf::cli {

/// Room format_g9() may need: "-1.23456789e-308" plus slack.
inline constexpr int kG9Chars = 32;

/// Writes v at `first` as std::to_chars(first, last, v, std::chars_format::general, 9) does
/// (printf's "%.9g": correctly rounded, trailing zeros dropped, inf/-inf/nan) and returns the
/// end; needs kG9Chars bytes. For 1e-13 <= |v| < 1e30 it scales v by an exact power of ten with
/// one rounding, which decides the nine digits unless the scaled value is exactly a half (a tie,
/// or next to one): those, and all other values, go to std::to_chars itself, whose exact path
/// (Ryu printf) takes several times as long.
char* format_g9(char* first, double v) noexcept;

}  // namespace iapf::cli
