// The lexical rules of SDL (language reference §1) as plain functions over a
// byte range. The X3 token parsers, error recovery, comment collection and
// the diagnostics all scan with these, so there is one definition of what a
// token is.
#pragma once
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace sdl::grammar::lex {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }
inline bool is_name_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
}
inline bool is_name_char(char c) {
  return is_name_start(c) || is_digit(c) || c == '.' || c == ':' || c == '-';
}
// What may follow a name, number or integer: a token ends at white space,
// a brace or a comment.
inline bool is_boundary(char c) { return is_space(c) || c == '{' || c == '}' || c == '%'; }

inline bool is_keyword(std::string_view w) {
  return w == "SECTION" || w == "CONTOUR" || w == "ADJNEXT" || w == "ADJPREV";
}

inline const char* skip_comment(const char* p, const char* end) {
  const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
  return nl ? static_cast<const char*>(nl) + 1 : end;
}

// White space and comments.
inline const char* skip_blank(const char* p, const char* end) {
  while (p != end) {
    if (is_space(*p)) ++p;
    else if (*p == '%') p = skip_comment(p, end);
    else break;
  }
  return p;
}

// The end of the "word" at p: what a user sees as one token when it is
// not a brace. Used for messages and for rejecting run-together tokens.
inline const char* word_end(const char* p, const char* end) {
  while (p != end && !is_boundary(*p)) ++p;
  return p;
}

// Keyword at p, not followed by a name character (SECTIONS is a name).
inline bool keyword_at(const char* p, const char* end, std::string_view kw) {
  auto n = static_cast<std::size_t>(end - p);
  return n >= kw.size() && std::memcmp(p, kw.data(), kw.size()) == 0 &&
         (n == kw.size() || !is_name_char(p[kw.size()]));
}

inline const char* skip_bom(const char* p, const char* end) {
  return end - p >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0 ? p + 3 : p;
}

// The next `{ SECTION` at or after p, comments skipped; end if none.
inline const char* next_section(const char* p, const char* end) {
  while (p != end) {
    if (*p == '%') {
      p = skip_comment(p, end);
    } else if (*p == '{' && keyword_at(skip_blank(p + 1, end), end, "SECTION")) {
      return p;
    } else {
      ++p;
    }
  }
  return end;
}

// Name: [A-Za-z_][A-Za-z0-9_.:-]*. `bad` is set to the first character that
// runs into the name without a boundary (`C1+x`).
struct NameScan {
  const char* end = nullptr;  // null: not a name at all
  const char* bad = nullptr;
};
inline NameScan scan_name(const char* p, const char* end) {
  if (p == end || !is_name_start(*p)) return {};
  const char* q = p + 1;
  while (q != end && is_name_char(*q)) ++q;
  return {q, q != end && !is_boundary(*q) ? q : nullptr};
}

enum class ScanStatus : std::uint8_t {
  Ok,
  None,       // nothing that looks like this token
  Malformed,  // starts like one but is not
  Overflow,   // integer above uint32, number above the double range
  NonFinite,  // nan / inf
};

struct IntegerScan {
  ScanStatus status = ScanStatus::None;
  std::uint64_t value = 0;
  const char* end = nullptr;  // end of the token (of the whole word when not Ok)
};

inline constexpr std::uint64_t max_integer = 0xFFFFFFFFu;

// Integer: [0-9]+, at most 2^32-1.
inline IntegerScan scan_integer(const char* p, const char* end) {
  if (p == end || !is_digit(*p)) return {};
  std::uint64_t v = 0;
  bool overflow = false;
  const char* q = p;
  for (; q != end && is_digit(*q); ++q) {
    v = v * 10 + static_cast<std::uint64_t>(*q - '0');
    if (v > max_integer) {
      overflow = true;
      v = max_integer + 1;  // saturate: stays far from uint64 wrap-around
    }
  }
  if (q != end && !is_boundary(*q)) return {ScanStatus::Malformed, 0, word_end(q, end)};
  return {overflow ? ScanStatus::Overflow : ScanStatus::Ok, v, q};
}

struct NumberScan {
  ScanStatus status = ScanStatus::None;
  double value = 0;
  const char* end = nullptr;
};

namespace detail {
inline char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }
inline bool iequals(const char* b, const char* e, std::string_view w) {
  if (static_cast<std::size_t>(e - b) != w.size()) return false;
  for (std::size_t i = 0; i < w.size(); ++i)
    if (lower(b[i]) != w[i]) return false;
  return true;
}
}  // namespace detail

// The spellings strtod would take as non-finite; SDL rejects them by name.
inline bool is_non_finite_word(const char* b, const char* e) {
  if (b != e && (*b == '+' || *b == '-')) ++b;
  const char* paren = b;
  while (paren != e && *paren != '(') ++paren;
  return detail::iequals(b, e, "inf") || detail::iequals(b, e, "infinity") ||
         detail::iequals(b, paren, "nan");
}

namespace detail {

// Digit runs measured and converted eight bytes at a time (little-endian
// words; callers check `swar`): per-character loops mispredict their exit
// on nearly every number.
inline constexpr bool swar = std::endian::native == std::endian::little;
inline std::uint64_t load8(const char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
// How many of the eight bytes of v, first ones first, are ASCII digits.
inline unsigned digit_run(std::uint64_t v) {
  constexpr std::uint64_t high = 0x8080808080808080u;
  const std::uint64_t at_least_0 = ((v | high) - 0x3030303030303030u) & high;  // (b & 0x7f) >= '0'
  const std::uint64_t above_9 = ((v | high) - 0x3A3A3A3A3A3A3A3Au) & high;     // (b & 0x7f) > '9'
  const std::uint64_t digit = ~v & at_least_0 & ~above_9 & high;
  const std::uint64_t other = ~digit & high;
  return other ? static_cast<unsigned>(std::countr_zero(other)) / 8 : 8;
}
// The value of the first k (< 8) bytes of v, all digits.
inline std::uint64_t digits_value(std::uint64_t v, unsigned k) {
  if (k == 0) return 0;
  const unsigned shift = 64 - 8 * k;  // the k digits to the top, zeros before them
  v = (v << shift) - (0x3030303030303030u << shift);
  v = v * 10 + (v >> 8);
  v = (((v & 0x000000FF000000FFu) * 0x000F424000000064u) + (((v >> 16) & 0x000000FF000000FFu) * 0x0000271000000001u)) >> 32;
  return v;
}
inline constexpr std::uint64_t pow10_int[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};

}  // namespace detail

// Number: [+-]? (digits ('.' digits?)? | '.' digits) ([eE] [+-]? digits)?
// `1.` is a number. Conversion is correctly rounded, so the printer's
// shortest form reads back to the same double: a short mantissa with a small
// exponent is one exact IEEE operation (Clinger's fast path), anything else
// goes to from_chars.
inline NumberScan scan_number(const char* p, const char* end) {
  if (p == end) return {};
  const char* q = p;
  bool negative = false;
  if (*q == '+' || *q == '-') negative = *q++ == '-';
  std::uint64_t mantissa = 0;
  int digits = 0;  // significant digits in mantissa, leading zeros skipped
  int scale = 0;   // decimal exponent contributed by the point position
  bool exact = true;
  auto take = [&](char c) {
    if (digits == 0 && c == '0') return;
    if (digits < 19) {
      mantissa = mantissa * 10 + static_cast<std::uint64_t>(c - '0');
      ++digits;
    } else {
      exact = false;
    }
  };
  const char* int_begin = q;
  const char* int_end = q;
  const char* frac_begin = q;
  const char* frac_end = q;
  // Word at a time when each digit run ends within its word (at most 7 + 7
  // digits: every one is taken, as the loops below would take them).
  bool taken = false;
  if (detail::swar && end - q >= 8) {
    const std::uint64_t iw = detail::load8(q);
    const unsigned ki = detail::digit_run(iw);
    const char* f = q + ki;
    if (ki < 8 && *f != '.') {
      mantissa = detail::digits_value(iw, ki);
      q = int_end = frac_begin = frac_end = f;
      taken = true;
    } else if (ki < 8 && end - (f + 1) >= 8) {
      const std::uint64_t fw = detail::load8(f + 1);
      const unsigned kf = detail::digit_run(fw);
      if (kf < 8) {
        mantissa = detail::digits_value(iw, ki) * detail::pow10_int[kf] + detail::digits_value(fw, kf);
        scale = -static_cast<int>(kf);
        int_end = f;
        frac_begin = f + 1;
        q = frac_end = f + 1 + kf;
        taken = true;
      }
    }
  }
  if (!taken) {
    while (q != end && is_digit(*q)) take(*q++);
    int_end = frac_begin = frac_end = q;
    if (q != end && *q == '.') {
      frac_begin = ++q;
      while (q != end && is_digit(*q)) {
        take(*q++);
        if (exact) --scale;
      }
      frac_end = q;
    }
  }
  if (int_end == int_begin && frac_end == frac_begin) {
    const char* word = word_end(p, end);
    if (is_non_finite_word(p, word)) return {ScanStatus::NonFinite, 0, word};
    // Only a sign or a point: the user tried to write a number.
    bool looks_numeric = *p == '+' || *p == '-' || *p == '.';
    return {looks_numeric ? ScanStatus::Malformed : ScanStatus::None, 0, word};
  }
  std::int64_t exponent = 0;
  if (q != end && (*q == 'e' || *q == 'E')) {
    ++q;
    bool exp_negative = false;
    if (q != end && (*q == '+' || *q == '-')) exp_negative = *q++ == '-';
    const char* exp_begin = q;
    for (; q != end && is_digit(*q); ++q)
      if (exponent < 100000) exponent = exponent * 10 + (*q - '0');
    if (q == exp_begin) return {ScanStatus::Malformed, 0, word_end(q, end)};
    if (exp_negative) exponent = -exponent;
  }
  if (q != end && !is_boundary(*q)) return {ScanStatus::Malformed, 0, word_end(q, end)};

  // Fast path: mantissa and power of ten both exact in a double.
  static constexpr double pow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                     1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  std::int64_t e10 = exponent + scale;
  if (exact && mantissa < (std::uint64_t{1} << 53) && e10 >= -22 && e10 <= 22) {
    double v = static_cast<double>(mantissa);
    v = e10 < 0 ? v / pow10[-e10] : v * pow10[e10];
    return {ScanStatus::Ok, negative ? -v : v, q};
  }

  double v = 0;
  const char* from = *p == '+' ? p + 1 : p;
  auto [ptr, ec] = std::from_chars(from, q, v);
  if (ec == std::errc::result_out_of_range) {
    // Decimal magnitude of the leading significant digit says which way it went.
    std::int64_t magnitude = exponent;
    const char* d = int_begin;
    while (d != int_end && *d == '0') ++d;
    if (d != int_end) {
      magnitude += int_end - d - 1;
    } else {
      const char* f = frac_begin;
      while (f != frac_end && *f == '0') ++f;
      magnitude -= f - frac_begin + 1;
    }
    if (magnitude > 0) return {ScanStatus::Overflow, 0, q};
    return {ScanStatus::Ok, negative ? -0.0 : 0.0, q};  // underflow reads as zero
  }
  if (ec != std::errc() || ptr != q) return {ScanStatus::Malformed, 0, q};
  return {ScanStatus::Ok, v, q};
}

}  // namespace sdl::grammar::lex
