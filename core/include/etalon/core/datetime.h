// UTC instants parsed from ISO 8601 date-times with an explicit UTC offset (proleptic Gregorian calendar).
//
// Why an explicit offset is mandatory: a local time without an offset names a different instant in every
// time zone, and a sun position 1 h off is 15 degrees off in azimuth. So "2003-10-17T12:30:30" is rejected
// and the user must write "2003-10-17T12:30:30-07:00" or "...Z".
//
// Accepted form (ISO 8601 extended format, the RFC 3339 profile plus optional seconds):
//   YYYY-MM-DD('T'|'t')hh:mm[:ss[('.'|',')f+]]('Z'|'z'|('+'|'-')hh:mm)
// Years 0000..9999 (proleptic Gregorian, no Julian-calendar switch in 1582), hours 00..23, offsets up to
// 14:00 either way. Leap seconds (ss = 60) are rejected: UtcTime counts POSIX seconds, which have no
// representation for them, and 1 s is irrelevant to the sun (0.004 degrees of Earth rotation at most).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace etalon {

// An instant on the UTC scale, as POSIX time (every day has 86400 s). Integer seconds plus a fraction keep
// the instant exact to ~1e-16 s whatever the year, so the same instant written with different offsets is
// bit-identical; the Julian Day (a double near 2.4e6) is derived on demand with ~40 us resolution.
struct UtcTime {
  std::int64_t unixSeconds = 0;  // whole seconds since 1970-01-01T00:00:00Z (floor, also before 1970)
  double fraction_s = 0;         // fraction of the second, in [0, 1)

  friend bool operator==(const UtcTime&, const UtcTime&) = default;
};

// Parses `text`; on failure returns nullopt and, when `problem` is not null, a one-line reason for the user.
std::optional<UtcTime> TryParseIso8601(std::string_view text, std::string* problem = nullptr);

// Parses `text` or throws InputError("", jsonPath, reason); jsonPath names the flag or JSON value
// (e.g. "--time" or "sun.time") so the message points at the user's input.
UtcTime ParseIso8601(std::string_view text, const std::string& jsonPath = "");

// The instant as "YYYY-MM-DDThh:mm:ss.ffffffZ" (microseconds, truncated).
std::string FormatIso8601Utc(const UtcTime& t);

// Julian Day on the UT scale (days since -4712-01-01T12:00 in the Julian calendar). SPA eq. 4 gives the
// same number from calendar fields; here it comes from the POSIX count: JD = 2440587.5 + seconds / 86400.
double JulianDayUt(const UtcTime& t);

// Fractional Gregorian year (2000.0 at 2000-01-01T00:00Z, mean year of 365.2425 days), the argument of
// the Delta T models.
double DecimalYear(const UtcTime& t);

bool IsLeapYear(int year);             // Gregorian: divisible by 4, except centuries not divisible by 400
int DaysInMonth(int year, int month);  // month 1..12

// Days from 1970-01-01 to the given proleptic Gregorian date (negative before); fields are not validated.
std::int64_t DaysFromCivil(std::int64_t year, int month, int day);

}  // namespace etalon
