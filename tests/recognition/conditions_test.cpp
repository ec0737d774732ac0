// Reading a conditions file (recognition/src/conditions.cpp): the "uncertainty" key — its four sizes, their
// defaults, and bad values as one InputError naming the key.
#include "etalon/recognition/conditions.h"

#include <gtest/gtest.h>

#include <string>

#include "etalon/core/json_interop.h"
#include "support/input_error.h"

namespace etalon {
namespace {

constexpr const char* kCamera =
    R"("camera": {"position": [0, -0.3, 0.4], "look_at": [0, 0, 0], "width": 64, "height": 48, "hfov_deg": 40})";

Conditions FromText(const std::string& members) {
  const nlohmann::json j = ParseJsonText("{" + std::string(kCamera) + members + "}", "c.json");
  return ParseConditions(ReadJson(j, "c.json", ""));
}

void ExpectSizes(const Conditions& c, double position, double angle, double focal, double sun) {
  ASSERT_TRUE(c.uncertainty.has_value());
  EXPECT_EQ(c.uncertainty->cameraPosition_m, position);
  EXPECT_EQ(c.uncertainty->cameraAngle_deg, angle);
  EXPECT_EQ(c.uncertainty->focalRel, focal);
  EXPECT_EQ(c.uncertainty->sunAngle_deg, sun);
}

TEST(Conditions, UncertaintyIsReadWithItsFourSizes) {
  ExpectSizes(FromText(R"(, "uncertainty": {"camera_position_m": 0.003, "camera_angle_deg": 0.2,
      "focal_rel": 0.004, "sun_angle_deg": 2})"),
              0.003, 0.2, 0.004, 2.0);
}

TEST(Conditions, UncertaintyKeysDefaultToZeroAndItsAbsenceMeansExact) {
  EXPECT_FALSE(FromText("").uncertainty.has_value());
  ExpectSizes(FromText(R"(, "uncertainty": {"sun_angle_deg": 1.5})"), 0, 0, 0, 1.5);
}

TEST(Conditions, BadUncertaintyIsOneInputErrorNamingTheKey) {
  const struct {
    const char* members;
    const char* path;
  } cases[] = {
      {R"(, "uncertainty": {"camera_position_m": -0.001})", "uncertainty.camera_position_m"},
      {R"(, "uncertainty": {"focal_rel": "small"})", "uncertainty.focal_rel"},
      {R"(, "uncertainty": {"camera_angle_deg": 1e999})", ""},        // beyond a double: the parser's error
      {R"(, "uncertainty": {"sun_deg": 2})", "uncertainty.sun_deg"},  // unknown key
      {R"(, "uncertainty": 0.5)", "uncertainty"},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.members);
    const InputError e = test::ErrorOf([&] { FromText(k.members); });
    EXPECT_EQ(e.file(), "c.json");
    if (*k.path) EXPECT_EQ(e.jsonPath(), k.path);
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace etalon
