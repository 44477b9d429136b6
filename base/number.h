// Parsing of decimal numbers in text formats: std::from_chars plus the small
// prefix fixes text files need, and nothing locale-dependent.
//
// Accepted: an optional sign ('-' or '+'), digits with an optional fraction
// (leading-dot forms such as ".0083333" and "-.5" included), an optional
// exponent ("1.5e-07", "-4.0020632E-7"). Rejected: "nan", "inf", hexadecimal,
// empty text, and values outside the double range. The caller decides what may
// follow the number (a separator, usually); ParseNumber only reports where the
// number stopped. Thread-safe; allocates nothing.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <system_error>

namespace mocapdb {

// Parses a finite double starting at `begin`. On success stores it in *value
// and returns the first character after the number; returns nullptr if no
// finite number starts at `begin`.
inline const char* ParseNumber(const char* begin, const char* end, double* value) {
  const char* p = begin;
  // std::from_chars accepts no leading '+'. It does accept a leading '.'
  // (libstdc++ 12; pinned by a test), so only the sign needs fixing here.
  if (p != end && *p == '+') ++p;
  if (p == end) return nullptr;
  // Refuse "nan"/"inf" and anything not starting like a decimal number before
  // from_chars sees it, so those spellings never reach the motion data.
  char first = *p == '-' && p + 1 != end ? p[1] : *p;
  if (!((first >= '0' && first <= '9') || first == '.')) return nullptr;
  if (*p == '-' && begin != p) return nullptr;  // "+-5"
  auto [stop, error] = std::from_chars(p, end, *value, std::chars_format::general);
  if (error != std::errc() || !std::isfinite(*value)) return nullptr;
  return stop;
}

// Parses a non-negative decimal integer (no sign, no fraction). Returns the
// first character after it, or nullptr if there is none or it overflows.
inline const char* ParseUnsignedInteger(const char* begin, const char* end, uint64_t* value) {
  if (begin == end || *begin < '0' || *begin > '9') return nullptr;
  auto [stop, error] = std::from_chars(begin, end, *value);
  if (error != std::errc()) return nullptr;
  return stop;
}

}  // namespace mocapdb
