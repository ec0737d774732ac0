#include "etalon/core/datetime.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "etalon/core/error.h"

namespace etalon {
namespace {

UtcTime Parse(const std::string& text) {
  std::string problem;
  const auto t = TryParseIso8601(text, &problem);
  EXPECT_TRUE(t.has_value()) << text << ": " << problem;
  return t.value_or(UtcTime{});
}

void ExpectRejected(const std::string& text, const std::string& expected_in_problem) {
  std::string problem;
  EXPECT_FALSE(TryParseIso8601(text, &problem).has_value()) << text;
  EXPECT_NE(problem.find(expected_in_problem), std::string::npos) << text << " -> " << problem;
}

TEST(DateTime, ParsesOffsetsToTheSameInstant) {
  const UtcTime utc = Parse("2003-10-17T19:30:30Z");
  EXPECT_EQ(Parse("2003-10-17T12:30:30-07:00"), utc);
  EXPECT_EQ(Parse("2003-10-18T01:00:30+05:30"), utc);
  EXPECT_EQ(Parse("2003-10-17T19:30:30+00:00"), utc);
  EXPECT_EQ(Parse("2003-10-17T19:30:30-00:00"), utc);
  EXPECT_EQ(Parse("2003-10-17t19:30:30z"), utc);
  EXPECT_EQ(Parse("2003-10-17T09:30:30-10:00"), utc);
  EXPECT_EQ(utc.unixSeconds, 1066419030);
  EXPECT_EQ(utc.fraction_s, 0.0);
}

TEST(DateTime, ParsesTheReferenceOffsets) {
  EXPECT_EQ(Parse("2010-07-23T21:58:36-09:30"), Parse("2010-07-24T07:28:36Z"));
  EXPECT_EQ(Parse("2001-04-17T04:09:40+10:00"), Parse("2001-04-16T18:09:40Z"));
  EXPECT_EQ(Parse("2049-01-05T16:48:48+05:45"), Parse("2049-01-05T11:03:48Z"));
  EXPECT_EQ(Parse("2020-01-01T00:00:00+14:00"), Parse("2019-12-31T10:00:00Z"));
  EXPECT_EQ(Parse("2020-01-01T00:00:00-14:00"), Parse("2020-01-01T14:00:00Z"));
}

TEST(DateTime, SecondsAreOptionalAndFractionsKept) {
  EXPECT_EQ(Parse("2003-10-17T19:30Z"), Parse("2003-10-17T19:30:00Z"));
  const UtcTime t = Parse("2003-10-17T19:30:30.25Z");
  EXPECT_EQ(t.unixSeconds, 1066419030);
  EXPECT_EQ(t.fraction_s, 0.25);
  EXPECT_EQ(Parse("2003-10-17T19:30:30,25Z"), t);  // ISO 8601 allows the comma
  EXPECT_EQ(Parse("2003-10-17T19:30:30.000001Z").fraction_s, 1e-6);
  // A digit string that rounds to 1.0 in double carries into the seconds instead of leaving fraction = 1.
  const UtcTime carried = Parse("2003-10-17T19:30:30.99999999999999999999Z");
  EXPECT_EQ(carried.unixSeconds, 1066419031);
  EXPECT_EQ(carried.fraction_s, 0.0);
}

TEST(DateTime, BeforeTheEpochUsesFloorSeconds) {
  const UtcTime t = Parse("1969-12-31T23:59:59.5Z");
  EXPECT_EQ(t.unixSeconds, -1);
  EXPECT_EQ(t.fraction_s, 0.5);
  EXPECT_EQ(FormatIso8601Utc(t), "1969-12-31T23:59:59.500000Z");
  EXPECT_EQ(FormatIso8601Utc(Parse("1900-03-01T00:00:00+01:00")), "1900-02-28T23:00:00.000000Z");
}

TEST(DateTime, RequiresAnOffset) {
  ExpectRejected("2003-10-17T12:30:30", "no UTC offset");
  ExpectRejected("2003-10-17T12:30", "no UTC offset");
  ExpectRejected("2003-10-17", "time of day and a UTC offset are required");
  ExpectRejected("2003-10-17T12:30:30.5", "no UTC offset");
}

TEST(DateTime, RejectsOutOfRangeFields) {
  ExpectRejected("2003-13-17T12:30:30Z", "month 13");
  ExpectRejected("2003-00-17T12:30:30Z", "month 0");
  ExpectRejected("2003-02-30T12:30:30Z", "day 30");
  ExpectRejected("2003-04-31T12:30:30Z", "day 31");
  ExpectRejected("2003-01-00T12:30:30Z", "day 0");
  ExpectRejected("2003-10-17T25:30:30Z", "hour 25");
  ExpectRejected("2003-10-17T24:00:00Z", "hour 24");
  ExpectRejected("2003-10-17T12:60:30Z", "minute 60");
  ExpectRejected("2003-10-17T12:30:61Z", "second 61");
  ExpectRejected("2016-12-31T23:59:60Z", "leap second");
  ExpectRejected("2003-10-17T12:30:30+14:01", "exceeds 14:00");
  ExpectRejected("2003-10-17T12:30:30-15:00", "exceeds 14:00");
  ExpectRejected("2003-10-17T12:30:30+05:60", "offset minute 60");
}

TEST(DateTime, RejectsMalformedText) {
  ExpectRejected("", "empty");
  ExpectRejected("2003-10-17T12:30:30Zjunk", "unexpected text after the UTC offset");
  ExpectRejected("2003-10-17T12:30:30-07:00 ", "unexpected text after the UTC offset");
  ExpectRejected(" 2003-10-17T12:30:30Z", "4-digit year");
  ExpectRejected("2003-10-17 12:30:30Z", "expected 'T'");
  ExpectRejected("03-10-17T12:30:30Z", "4-digit year");
  ExpectRejected("2003-1-17T12:30:30Z", "2-digit month");
  ExpectRejected("2003-10-17T12:30:30.Z", "digits after the decimal sign");
  ExpectRejected("2003-10-17T12:30:30-0700", "expected ':' in the UTC offset");
  ExpectRejected("2003-10-17T12:30:30-07", "expected ':' in the UTC offset");
  ExpectRejected("2003-10-17T12:30:30 PST", "unexpected character ' '");
  ExpectRejected("+2003-10-17T12:30:30Z", "4-digit year");
  ExpectRejected(std::string("2003-10-17T12:30:30Z\0", 21), "unexpected text");
}

TEST(DateTime, LeapYears) {
  EXPECT_TRUE(IsLeapYear(2000));
  EXPECT_TRUE(IsLeapYear(2004));
  EXPECT_FALSE(IsLeapYear(1900));
  EXPECT_FALSE(IsLeapYear(2100));
  EXPECT_FALSE(IsLeapYear(2003));
  Parse("2000-02-29T12:00:00Z");
  Parse("2004-02-29T12:00:00Z");
  ExpectRejected("1900-02-29T12:00:00Z", "not a leap year");
  ExpectRejected("2100-02-29T12:00:00Z", "not a leap year");
  ExpectRejected("2003-02-29T12:00:00Z", "not a leap year");
  // The leap day really is a day: 2000-02-28 to 2000-03-01 spans 2 days, 1900 and 2100 only 1.
  EXPECT_EQ(Parse("2000-03-01T00:00Z").unixSeconds - Parse("2000-02-28T00:00Z").unixSeconds, 2 * 86400);
  EXPECT_EQ(Parse("1900-03-01T00:00Z").unixSeconds - Parse("1900-02-28T00:00Z").unixSeconds, 86400);
  EXPECT_EQ(Parse("2100-03-01T00:00Z").unixSeconds - Parse("2100-02-28T00:00Z").unixSeconds, 86400);
}

TEST(DateTime, ThrowingParserNamesTheInput) {
  try {
    ParseIso8601("2003-10-17T12:30:30", "--time");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.jsonPath(), "--time");
    EXPECT_EQ(e.file(), "");
    EXPECT_NE(e.problem().find("no UTC offset"), std::string::npos) << e.problem();
  }
  EXPECT_EQ(ParseIso8601("2003-10-17T19:30:30Z", "sun.time"), Parse("2003-10-17T19:30:30Z"));
}

TEST(DateTime, JulianDay) {
  // Published values: SPA test case (Reda & Andreas Table A5), J2000.0, J1900.0-based epochs, Meeus ex. 7.a.
  EXPECT_NEAR(JulianDayUt(Parse("2003-10-17T12:30:30-07:00")), 2452930.312847, 5e-7);
  EXPECT_EQ(JulianDayUt(Parse("2000-01-01T12:00:00Z")), 2451545.0);
  EXPECT_EQ(JulianDayUt(Parse("1900-01-01T12:00:00Z")), 2415021.0);
  EXPECT_EQ(JulianDayUt(Parse("2100-01-01T00:00:00Z")), 2488069.5);
  EXPECT_NEAR(JulianDayUt(Parse("1957-10-04T19:26:24Z")), 2436116.31, 1e-9);
  EXPECT_EQ(JulianDayUt(Parse("1970-01-01T00:00:00Z")), 2440587.5);
  EXPECT_EQ(JulianDayUt(Parse("0000-01-01T00:00:00Z")), 1721059.5);  // proleptic Gregorian year 0
}

TEST(DateTime, JulianDayKeepsSubMillisecondResolution1900To2100) {
  for (const char* base : {"1900-01-01T00:00:00", "2000-06-15T12:00:00", "2100-12-31T23:59:58"}) {
    const UtcTime a = Parse(std::string(base) + "Z");
    const UtcTime b = Parse(std::string(base) + ".0005Z");
    const double dt_s = (JulianDayUt(b) - JulianDayUt(a)) * 86400.0;
    EXPECT_NEAR(dt_s, 0.0005, 1e-4) << base;  // one ulp of JD near 2.4e6 is 40 us
  }
}

TEST(DateTime, DaysFromCivilRoundTripsThroughFormatting) {
  // Every 97th day over 0001..9999 survives Format(Parse(x)), covering all month/leap-year cases.
  for (std::int64_t days = DaysFromCivil(1, 1, 1); days < DaysFromCivil(9999, 12, 31); days += 97) {
    UtcTime t;
    t.unixSeconds = days * 86400 + 3723;
    const std::string text = FormatIso8601Utc(t);
    ASSERT_EQ(Parse(text), t) << text;
  }
}

TEST(DateTime, DecimalYear) {
  EXPECT_DOUBLE_EQ(DecimalYear(Parse("2000-01-01T00:00:00Z")), 2000.0);
  EXPECT_NEAR(DecimalYear(Parse("2003-10-17T19:30:30Z")), 2003.79, 0.01);
  EXPECT_NEAR(DecimalYear(Parse("1900-07-02T12:00:00Z")), 1900.5, 0.01);
}

}  // namespace
}  // namespace etalon
