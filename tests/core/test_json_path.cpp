#include <gtest/gtest.h>

#include "core/json_path.hpp"

namespace magnav {
namespace {

const nlohmann::json kDoc = nlohmann::json::parse(R"({"overall": {"rmse_mm": 2.5, "iae_mm_s": null},
  "segments": [{"name": "a", "rmse_mm": 1.0}, {"name": "b", "rmse_mm": 3.0}], "a/b": {"c~d": 7}})");

TEST(JsonPath, DottedAndPointerPathsNameTheSameValues) {
  ASSERT_NE(json_at(kDoc, "overall.rmse_mm"), nullptr);
  EXPECT_EQ(*json_at(kDoc, "overall.rmse_mm"), 2.5);
  EXPECT_EQ(json_at(kDoc, "overall.rmse_mm"), json_at(kDoc, "/overall/rmse_mm"));
  EXPECT_EQ(*json_at(kDoc, "segments.1.rmse_mm"), 3.0);
  EXPECT_EQ(*json_at(kDoc, "/segments/0/name"), "a");
  // A null value is there; a missing one is not.
  ASSERT_NE(json_at(kDoc, "overall.iae_mm_s"), nullptr);
  EXPECT_TRUE(json_at(kDoc, "overall.iae_mm_s")->is_null());
  EXPECT_EQ(json_at(kDoc, "overall.max_abs_mm"), nullptr);
  EXPECT_EQ(json_at(kDoc, "segments.2.name"), nullptr);
  EXPECT_EQ(json_at(kDoc, "segments.x"), nullptr);
  EXPECT_EQ(json_at(kDoc, "/overall/~2"), nullptr) << "a malformed pointer names nothing";
  // Keys holding '/' and '~' are escaped in a dotted path's pointer.
  EXPECT_EQ(*json_at(kDoc, "a/b.c~d"), 7);
}

TEST(JsonPath, SettingCreatesTheObjectsOnTheWay) {
  nlohmann::json patch = nlohmann::json::object();
  set_json_at(patch, "overrides.firmware.steering.kp_mm_s_per_mm", 20.5);
  set_json_at(patch, "overrides.firmware.steering.kd_mm_s_per_mm_per_s", 1);
  set_json_at(patch, "seed", 3);
  EXPECT_EQ(patch, nlohmann::json::parse(R"({"overrides": {"firmware": {"steering": {"kp_mm_s_per_mm": 20.5,
    "kd_mm_s_per_mm_per_s": 1}}}, "seed": 3})"));
  set_json_at(patch, "seed.first", 1);  // a scalar on the way becomes an object
  EXPECT_EQ(patch["seed"], nlohmann::json::parse(R"({"first": 1})"));
}

}  // namespace
}  // namespace magnav
