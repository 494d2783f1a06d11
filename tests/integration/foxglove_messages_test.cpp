// The Foxglove channel table and encoders (apps/foxglove_messages.hpp): every message parses as
// JSON and validates against its channel's schema (a checker of the JSON Schema keywords the
// schemas use: type, properties, required, items, additionalProperties, enum, minimum,
// maximum), and the values land where Foxglove reads them.
#include "aerobat/apps/foxglove_messages.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include <boost/beast/core/detail/base64.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace aerobat::apps::foxglove {
namespace {

using nlohmann::json;

bool hasType(const json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "integer") return v.is_number_integer();
  if (type == "number") return v.is_number();
  if (type == "null") return v.is_null();
  return false;
}

/// Appends a line per violation of `schema` by `v` at `path`.
void validate(const json& schema, const json& v, const std::string& path, std::string& errors) {
  if (schema.contains("type")) {
    const json& t = schema["type"];
    bool ok = false;
    if (t.is_array()) {
      for (const auto& one : t) ok = ok || hasType(v, one.get<std::string>());
    } else {
      ok = hasType(v, t.get<std::string>());
    }
    if (!ok) {
      errors += path + ": expected " + t.dump() + ", got " + v.dump().substr(0, 40) + "\n";
      return;
    }
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || e == v;
    if (!found) errors += path + ": " + v.dump() + " not in " + schema["enum"].dump() + "\n";
  }
  if (v.is_number() && schema.contains("minimum") && v.get<double>() < schema["minimum"].get<double>()) {
    errors += path + ": below minimum\n";
  }
  if (v.is_number() && schema.contains("maximum") && v.get<double>() > schema["maximum"].get<double>()) {
    errors += path + ": above maximum\n";
  }
  if (v.is_object()) {
    for (const auto& r : schema.value("required", json::array())) {
      if (!v.contains(r.get<std::string>())) errors += path + ": missing " + r.get<std::string>() + "\n";
    }
    const json props = schema.value("properties", json::object());
    for (const auto& [key, value] : v.items()) {
      if (props.contains(key)) {
        validate(props[key], value, path + "." + key, errors);
      } else if (schema.contains("additionalProperties")) {
        validate(schema["additionalProperties"], value, path + "." + key, errors);
      } else {
        errors += path + ": unexpected key " + key + "\n";
      }
    }
  }
  if (v.is_array() && schema.contains("items")) {
    for (std::size_t i = 0; i < v.size(); ++i) validate(schema["items"], v[i], path + "[" + std::to_string(i) + "]", errors);
  }
}

json checked(Channel c, const std::string& message) {
  const json schema = json::parse(schemaText(c));
  const json m = json::parse(message);
  std::string errors;
  validate(schema, m, std::string(channelInfo(c).topic), errors);
  EXPECT_EQ(errors, "") << message.substr(0, 300);
  return m;
}

std::vector<std::uint8_t> decodeBase64(const std::string& text) {
  namespace b64 = boost::beast::detail::base64;
  std::vector<std::uint8_t> out(b64::decoded_size(text.size()));
  out.resize(b64::decode(out.data(), text.data(), text.size()).first);
  return out;
}

core::StateVector someState() {
  core::StateVector x = core::StateVector::Zero();
  x.segment<3>(core::sx::kPos) << 1.0, 2.0, 1.5;
  x.segment<3>(core::sx::kEuler) << 0.1, -0.2, std::numbers::pi / 2;  // roll, pitch, yaw
  x.segment<3>(core::sx::kVel) << 6.0, 0.0, 0.0;
  x[core::sx::kThrust] = 2.5;
  return x;
}

TEST(FoxgloveMessages, TheTableHasEveryChannelOnceWithAParsableSchemaNamedAsItsTitle) {
  std::set<std::string_view> topics;
  ASSERT_EQ(channels().size(), static_cast<std::size_t>(Channel::kCount));
  for (std::size_t i = 0; i < channels().size(); ++i) {
    const ChannelInfo& c = channels()[i];
    EXPECT_EQ(static_cast<std::size_t>(c.channel), i);
    EXPECT_TRUE(topics.insert(c.topic).second) << c.topic;
    const json schema = json::parse(schemaText(c.channel));
    EXPECT_EQ(schema["title"], std::string(c.schema_name)) << c.topic;
    EXPECT_EQ(schema["type"], "object");
  }
  // Foxglove draws these without configuration only under their well-known names.
  EXPECT_EQ(channelInfo(Channel::kMap).schema_name, "foxglove.Grid");
  EXPECT_EQ(channelInfo(Channel::kCameraLeft).schema_name, "foxglove.CompressedImage");
}

TEST(FoxgloveMessages, PoseAndTransformCarryTheStatesPositionAndAttitude) {
  const core::StateVector x = someState();
  const json pose = checked(Channel::kEstimatePose, poseInFrame(1'500'000'000, x));
  EXPECT_EQ(pose["timestamp"]["sec"], 1);
  EXPECT_EQ(pose["timestamp"]["nsec"], 500'000'000);
  EXPECT_EQ(pose["frame_id"], "world");
  EXPECT_DOUBLE_EQ(pose["pose"]["position"]["y"].get<double>(), 2.0);
  const auto& o = pose["pose"]["orientation"];
  const Eigen::Quaterniond q(o["w"].get<double>(), o["x"].get<double>(), o["y"].get<double>(), o["z"].get<double>());
  // Body x (forward) at yaw 90° and pitch -0.2 (nose up in z-y-x with z up): points along +y, up.
  const Eigen::Vector3d forward = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(forward.y(), std::cos(0.2), 1e-12);
  EXPECT_NEAR(forward.z(), std::sin(0.2), 1e-12);
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);

  const json tf = checked(Channel::kTf, frameTransform(0, kWorldFrame, kBodyFrame, x.segment<3>(0), q));
  EXPECT_EQ(tf["parent_frame_id"], "world");
  EXPECT_EQ(tf["child_frame_id"], "base_link");
}

TEST(FoxgloveMessages, TheGimballedCameraStaysLevelWhateverTheBodysRollAndPitch) {
  core::StateVector x = core::StateVector::Zero();
  x.segment<3>(core::sx::kPos) << 3.0, 4.0, 1.5;
  x.segment<3>(core::sx::kEuler) << 0.4, -0.3, 0.7;  // roll, pitch, yaw
  const Eigen::Quaterniond q_BtoW = attitude(x);
  const json cam = checked(Channel::kTf, gimbalCameraTransform(0, x));
  EXPECT_EQ(cam["parent_frame_id"], "base_link");
  EXPECT_EQ(cam["child_frame_id"], "camera_left");
  const auto& r = cam["rotation"];
  const Eigen::Quaterniond q_CtoB(r["w"].get<double>(), r["x"].get<double>(), r["y"].get<double>(), r["z"].get<double>());
  const Eigen::Quaterniond q_CtoW = q_BtoW * q_CtoB;
  // In world: the optical axis horizontal along the yaw, the image's y axis straight down.
  EXPECT_TRUE((q_CtoW * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d(std::cos(0.7), std::sin(0.7), 0.0), 1e-12));
  EXPECT_TRUE((q_CtoW * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(cam["translation"]["x"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(cam["translation"]["z"].get<double>(), 0.0, 1e-12);
}

TEST(FoxgloveMessages, StateAndCovarianceAreNamedNumbersWithNaNAsNull) {
  const json s = checked(Channel::kTruthState, vehicleState(0, someState(), true, 0.8, std::nan("")));
  EXPECT_NEAR(s["euler_deg"]["yaw"].get<double>(), 90.0, 1e-9);
  EXPECT_DOUBLE_EQ(s["speed_mps"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(s["clearance_m"].get<double>(), 0.8);
  EXPECT_TRUE(s["goal_distance_m"].is_null());
  Eigen::Matrix<double, 9, 1> var;
  var << 1e-4, 1e-4, 4e-4, 0.01, 0.04, 0.09, 0.25, 1.0, 2.25;
  const json c = checked(Channel::kCovariance, covariance(0, var));
  EXPECT_NEAR(c["sigma_position_m"]["z"].get<double>(), 1.5, 1e-12);
  EXPECT_NEAR(c["sigma_attitude_deg"]["z"].get<double>(), 0.02 * 180.0 / std::numbers::pi, 1e-12);
}

TEST(FoxgloveMessages, ALineStripHasEveryPointAndAnEmptyOneChangesNothing) {
  const std::vector<Eigen::Vector3d> pts{{0, 0, 1}, {1, 0, 1}, {2, 1, 1.2}};
  const json u = checked(Channel::kTrajectory, lineStrip(0, "trajectory", pts, kPlanColor, 0.05));
  ASSERT_EQ(u["entities"].size(), 1U);
  const auto& e = u["entities"][0];
  EXPECT_EQ(e["id"], "trajectory");
  ASSERT_EQ(e["lines"].size(), 1U);
  EXPECT_EQ(e["lines"][0]["points"].size(), 3U);
  EXPECT_DOUBLE_EQ(e["lines"][0]["points"][2]["z"].get<double>(), 1.2);
  const json empty = checked(Channel::kTrajectory, lineStrip(0, "trajectory", {}, kPlanColor, 0.05));
  EXPECT_TRUE(empty["entities"].empty());
  EXPECT_TRUE(empty["deletions"].empty());
}

TEST(FoxgloveMessages, TheGridMapsCellStatesToOccupancyBytesRowByRow) {
  // 3 x 2, row 0 at the bottom: unknown, free, occupied / occupied, unknown, free.
  const std::vector<std::uint8_t> cells{0, 1, 2, 2, 0, 1};
  GridView g;
  g.width = 3;
  g.height = 2;
  g.resolution = 0.1;
  g.origin_x = -1.0;
  g.origin_y = 2.0;
  g.z = 1.5;
  g.cells = cells;
  const json m = checked(Channel::kMap, grid(0, g));
  EXPECT_EQ(m["column_count"], 3);
  EXPECT_EQ(m["row_stride"], 3);
  EXPECT_EQ(m["cell_stride"], 1);
  EXPECT_DOUBLE_EQ(m["pose"]["position"]["x"].get<double>(), -1.0);
  EXPECT_DOUBLE_EQ(m["pose"]["position"]["z"].get<double>(), 1.5);
  EXPECT_EQ(decodeBase64(m["data"]), (std::vector<std::uint8_t>{50, 0, 100, 100, 50, 0}));
}

TEST(FoxgloveMessages, FrontiersAreACubePerCellAndASpherePerMean) {
  std::vector<FrontierView> groups(2);
  groups[0].mean_W = {1, 1};
  groups[0].cells_W = {{1, 0.9}, {1, 1.1}};
  groups[1].mean_W = {5, 2};
  groups[1].cells_W = {{5, 2}};
  const json u = checked(Channel::kFrontiers, frontiers(0, groups, 0.1, 1.5));
  EXPECT_EQ(u["entities"][0]["cubes"].size(), 3U);
  EXPECT_EQ(u["entities"][0]["spheres"].size(), 2U);
}

TEST(FoxgloveMessages, AMono8ImageBecomesAJpegOfTheSameSize) {
  const int w = 64, h = 48;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w * h));
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) px[static_cast<std::size_t>(r * w + c)] = static_cast<std::uint8_t>((r * 4 + c) % 256);
  }
  const auto jpeg = encodeJpeg(w, h, w, px);
  ASSERT_GT(jpeg.size(), 4U);
  EXPECT_EQ(jpeg[0], 0xFF);  // SOI
  EXPECT_EQ(jpeg[1], 0xD8);
  const json m = checked(Channel::kCameraLeft, compressedImage(0, jpeg));
  EXPECT_EQ(m["format"], "jpeg");
  EXPECT_EQ(m["frame_id"], "camera_left");
  EXPECT_EQ(decodeBase64(m["data"]), jpeg);
  EXPECT_TRUE(encodeJpeg(w, h, w, std::span(px).first(10)).empty());  // too few pixels
}

TEST(FoxgloveMessages, TaskStatsAreKeyedByTaskInMilliseconds) {
  const std::vector<TaskStatView> tasks{{"planning", 5, 200, 170, 2, 1, 28000, 76500, 90000, 300},
                                        {"control", 100, 10, 3400, 0, 0, 40, 90, 120, 20}};
  const json m = checked(Channel::kTaskStats, taskStats(0, tasks));
  EXPECT_DOUBLE_EQ(m["tasks"]["planning"]["exec_p99_ms"].get<double>(), 76.5);
  EXPECT_EQ(m["tasks"]["control"]["cycles"], 3400);
}

TEST(FoxgloveMessages, EventsAreLogLinesWithALevelByKind) {
  core::Event e;
  e.kind = core::EventKind::kDeadlineMiss;
  e.t_ns = 2'000'000'000;
  e.cycle = 7;
  e.setTask("planning");
  e.setDetail("exec 212 ms");
  const json miss = checked(Channel::kEvents, log(eventView(e)));
  EXPECT_EQ(miss["level"], 3);
  EXPECT_EQ(miss["name"], "planning");
  EXPECT_NE(miss["message"].get<std::string>().find("deadline_miss cycle 7: exec 212 ms"), std::string::npos);
  e.kind = core::EventKind::kCollision;
  EXPECT_EQ(checked(Channel::kEvents, log(eventView(e)))["level"], 4);
  e.kind = core::EventKind::kGoalReached;
  e.setDetail("\xE2\x82");  // a UTF-8 sequence cut short by the detail's byte limit
  EXPECT_EQ(checked(Channel::kEvents, log(eventView(e)))["level"], 2);
}

}  // namespace
}  // namespace aerobat::apps::foxglove
