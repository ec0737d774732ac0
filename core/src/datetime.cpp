#include "etalon/core/datetime.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "etalon/core/error.h"

namespace etalon {
namespace {

constexpr std::int64_t kSecondsPerDay = 86400;
constexpr double kJulianDayOfUnixEpoch = 2440587.5;  // 1970-01-01T00:00:00Z

// Floor division, so that instants before 1970 split into (day, second of day) with 0 <= second < 86400.
std::int64_t FloorDiv(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

struct CivilDate {
  std::int64_t year;
  int month, day;
};

// Inverse of DaysFromCivil: the same 400-year-era decomposition run backwards.
CivilDate CivilFromDays(std::int64_t days) {
  days += 719468;  // shift the epoch to 0000-03-01, so leap days fall at the end of the shifted year
  const std::int64_t era = FloorDiv(days, 146097);
  const std::int64_t dayOfEra = days - era * 146097;  // [0, 146096]
  const std::int64_t yearOfEra = (dayOfEra - dayOfEra / 1460 + dayOfEra / 36524 - dayOfEra / 146096) / 365;  // [0, 399]
  const std::int64_t dayOfYear = dayOfEra - (365 * yearOfEra + yearOfEra / 4 - yearOfEra / 100);
  const std::int64_t shiftedMonth = (5 * dayOfYear + 2) / 153;  // 0 = March
  const int day = static_cast<int>(dayOfYear - (153 * shiftedMonth + 2) / 5 + 1);
  const int month = static_cast<int>(shiftedMonth < 10 ? shiftedMonth + 3 : shiftedMonth - 9);
  return {yearOfEra + era * 400 + (month <= 2 ? 1 : 0), month, day};
}

// A cursor over the text with the small grammar of the accepted ISO 8601 profile.
class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  bool AtEnd() const { return pos_ == text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  std::size_t Position() const { return pos_; }
  void Advance() { ++pos_; }

  // Exactly `count` ASCII digits.
  std::optional<int> Digits(int count) {
    int value = 0;
    for (int i = 0; i < count; ++i) {
      const char c = Peek();
      if (c < '0' || c > '9') return std::nullopt;
      value = value * 10 + (c - '0');
      Advance();
    }
    return value;
  }

  bool Accept(char c) {
    if (Peek() != c) return false;
    Advance();
    return true;
  }

  // The digits after the decimal sign, as a fraction in [0, 1]; at least one digit is required.
  std::optional<double> Fraction() {
    const std::size_t start = pos_;
    while (Peek() >= '0' && Peek() <= '9') Advance();
    if (pos_ == start) return std::nullopt;
    // from_chars is locale-independent and correctly rounded; long digit strings may round up to 1.0,
    // which the caller carries into the seconds.
    const std::string decimal = "0." + std::string(text_.substr(start, pos_ - start));
    double value = 0;
    const auto result = std::from_chars(decimal.data(), decimal.data() + decimal.size(), value);
    if (result.ec != std::errc() || result.ptr != decimal.data() + decimal.size()) return std::nullopt;
    return value;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

std::string Quoted(std::string_view text) {
  // Keep the message one line and bounded even for hostile input.
  std::string s;
  for (char c : text.substr(0, 64)) s += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (text.size() > 64) s += "...";
  return "\"" + s + "\"";
}

std::optional<UtcTime> Fail(std::string* problem, std::string_view text, const std::string& why) {
  if (problem != nullptr) {
    *problem = "invalid ISO 8601 time " + Quoted(text) + ": " + why +
               " (expected e.g. 2003-10-17T12:30:30-07:00 or 2003-10-17T19:30:30Z)";
  }
  return std::nullopt;
}

std::string OutOfRange(const char* field, int value, int lo, int hi) {
  return std::string(field) + " " + std::to_string(value) + " is out of range " + std::to_string(lo) + ".." +
         std::to_string(hi);
}

}  // namespace

bool IsLeapYear(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

int DaysInMonth(int year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12) return 0;
  return month == 2 && IsLeapYear(year) ? 29 : kDays[month - 1];
}

// Counts days in 400-year eras of 146097 days from 0000-03-01 (H. Hinnant's "days_from_civil" method):
// starting the year in March puts the leap day last, so the month lengths follow a fixed pattern.
std::int64_t DaysFromCivil(std::int64_t year, int month, int day) {
  year -= month <= 2 ? 1 : 0;
  const std::int64_t era = FloorDiv(year, 400);
  const std::int64_t yearOfEra = year - era * 400;                                               // [0, 399]
  const std::int64_t dayOfYear = (153 * (month > 2 ? month - 3 : month + 9) + 2) / 5 + day - 1;  // [0, 365]
  const std::int64_t dayOfEra = yearOfEra * 365 + yearOfEra / 4 - yearOfEra / 100 + dayOfYear;
  return era * 146097 + dayOfEra - 719468;
}

std::optional<UtcTime> TryParseIso8601(std::string_view text, std::string* problem) {
  Parser p(text);
  if (text.empty()) return Fail(problem, text, "the text is empty");

  // Date: YYYY-MM-DD. Signed or 5+ digit years (ISO 8601 "expanded" form) are not accepted.
  const auto year = p.Digits(4);
  if (!year) return Fail(problem, text, "the date must start with a 4-digit year");
  if (!p.Accept('-')) return Fail(problem, text, "expected '-' after the year (format YYYY-MM-DD)");
  const auto month = p.Digits(2);
  if (!month) return Fail(problem, text, "expected a 2-digit month");
  if (!p.Accept('-')) return Fail(problem, text, "expected '-' after the month (format YYYY-MM-DD)");
  const auto day = p.Digits(2);
  if (!day) return Fail(problem, text, "expected a 2-digit day");
  if (*month < 1 || *month > 12) return Fail(problem, text, OutOfRange("month", *month, 1, 12));
  if (*day < 1 || *day > DaysInMonth(*year, *month)) {
    return Fail(problem, text,
                OutOfRange("day", *day, 1, DaysInMonth(*year, *month)) + " for " + std::to_string(*year) + "-" +
                    (*month < 10 ? "0" : "") + std::to_string(*month) +
                    (*month == 2 && *day == 29 ? " (not a leap year)" : ""));
  }
  if (p.AtEnd()) return Fail(problem, text, "a time of day and a UTC offset are required after the date");
  if (!p.Accept('T') && !p.Accept('t')) return Fail(problem, text, "expected 'T' between the date and the time");

  // Time: hh:mm[:ss[.f+]].
  const auto hour = p.Digits(2);
  if (!hour) return Fail(problem, text, "expected a 2-digit hour after 'T'");
  if (!p.Accept(':')) return Fail(problem, text, "expected ':' after the hour (format hh:mm:ss)");
  const auto minute = p.Digits(2);
  if (!minute) return Fail(problem, text, "expected a 2-digit minute");
  int second = 0;
  double fraction = 0;
  if (p.Accept(':')) {
    const auto s = p.Digits(2);
    if (!s) return Fail(problem, text, "expected 2-digit seconds");
    second = *s;
    if (p.Accept('.') || p.Accept(',')) {
      const auto f = p.Fraction();
      if (!f) return Fail(problem, text, "expected digits after the decimal sign of the seconds");
      fraction = *f;
    }
  }
  if (*hour > 23) return Fail(problem, text, OutOfRange("hour", *hour, 0, 23));
  if (*minute > 59) return Fail(problem, text, OutOfRange("minute", *minute, 0, 59));
  if (second == 60) return Fail(problem, text, "leap seconds (second 60) are not supported");
  if (second > 59) return Fail(problem, text, OutOfRange("second", second, 0, 59));

  // Offset: Z or +hh:mm / -hh:mm. Mandatory, see the header.
  int offset_s = 0;
  if (p.AtEnd()) {
    return Fail(problem, text, "no UTC offset; append 'Z' for UTC or the zone's offset such as '-07:00'");
  }
  if (p.Accept('Z') || p.Accept('z')) {
    offset_s = 0;
  } else if (p.Peek() == '+' || p.Peek() == '-') {
    const int sign = p.Peek() == '-' ? -1 : 1;
    p.Advance();
    const auto offH = p.Digits(2);
    if (!offH) return Fail(problem, text, "expected a 2-digit offset hour (format +hh:mm)");
    if (!p.Accept(':')) return Fail(problem, text, "expected ':' in the UTC offset (format +hh:mm)");
    const auto offM = p.Digits(2);
    if (!offM) return Fail(problem, text, "expected 2-digit offset minutes (format +hh:mm)");
    if (*offM > 59) return Fail(problem, text, OutOfRange("offset minute", *offM, 0, 59));
    // Real zones span UTC-12:00 .. UTC+14:00; allow 14:00 both ways.
    if (*offH * 60 + *offM > 14 * 60) return Fail(problem, text, "the UTC offset exceeds 14:00");
    offset_s = sign * (*offH * 3600 + *offM * 60);
  } else {
    return Fail(problem, text,
                std::string("unexpected character '") + p.Peek() + "' where the UTC offset ('Z' or +hh:mm) belongs");
  }
  if (!p.AtEnd()) {
    return Fail(problem, text, "unexpected text after the UTC offset at position " + std::to_string(p.Position()));
  }

  UtcTime t;
  t.unixSeconds = DaysFromCivil(*year, *month, *day) * kSecondsPerDay + *hour * 3600 + *minute * 60 + second - offset_s;
  if (fraction >= 1.0) {  // e.g. ".99999999999999999999" rounds to 1.0: carry into the seconds
    fraction = 0;
    t.unixSeconds += 1;
  }
  t.fraction_s = fraction;
  return t;
}

UtcTime ParseIso8601(std::string_view text, const std::string& jsonPath) {
  std::string problem;
  const auto t = TryParseIso8601(text, &problem);
  if (!t) throw InputError("", jsonPath, problem);
  return *t;
}

std::string FormatIso8601Utc(const UtcTime& t) {
  const std::int64_t days = FloorDiv(t.unixSeconds, kSecondsPerDay);
  const std::int64_t secondOfDay = t.unixSeconds - days * kSecondsPerDay;
  const CivilDate date = CivilFromDays(days);
  // Truncate (not round) so the printed second never becomes 60.
  const int micro = std::min(static_cast<int>(std::floor(std::clamp(t.fraction_s, 0.0, 1.0) * 1e6)), 999999);
  const int second = static_cast<int>(secondOfDay);  // [0, 86399]
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%04lld-%02d-%02dT%02d:%02d:%02d.%06dZ", static_cast<long long>(date.year),
                date.month, date.day, second / 3600, second / 60 % 60, second % 60, micro);
  return buffer;
}

double JulianDayUt(const UtcTime& t) {
  // Split into whole days (exact in double) and the day fraction, so the only rounding is the final add.
  const std::int64_t days = FloorDiv(t.unixSeconds, kSecondsPerDay);
  const std::int64_t secondOfDay = t.unixSeconds - days * kSecondsPerDay;
  const double dayFraction = (static_cast<double>(secondOfDay) + t.fraction_s) / 86400.0;
  return (kJulianDayOfUnixEpoch + static_cast<double>(days)) + dayFraction;
}

double DecimalYear(const UtcTime& t) {
  constexpr double kJulianDayOf2000 = 2451544.5;  // 2000-01-01T00:00Z
  return 2000.0 + (JulianDayUt(t) - kJulianDayOf2000) / 365.2425;
}

}  // namespace etalon
