#include "aerobat/apps/foxglove_messages.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <boost/beast/core/detail/base64.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "aerobat/core/rotation.hpp"
#include "aerobat/model/camera_rig.hpp"

namespace aerobat::apps::foxglove {

namespace {

using Json = nlohmann::ordered_json;

constexpr std::array<ChannelInfo, static_cast<std::size_t>(Channel::kCount)> kChannels{{
    {Channel::kTf, "/tf", "foxglove.FrameTransform"},
    {Channel::kTruthPose, "/aerobat/state/truth/pose", "foxglove.PoseInFrame"},
    {Channel::kEstimatePose, "/aerobat/state/estimate/pose", "foxglove.PoseInFrame"},
    {Channel::kTruthState, "/aerobat/state/truth", "aerobat.VehicleState"},
    {Channel::kEstimateState, "/aerobat/state/estimate", "aerobat.VehicleState"},
    {Channel::kCovariance, "/aerobat/state/estimate/covariance", "aerobat.Covariance"},
    {Channel::kTrajectory, "/aerobat/trajectory", "foxglove.SceneUpdate"},
    {Channel::kSmoothedPath, "/aerobat/smoothed_path", "foxglove.SceneUpdate"},
    {Channel::kMap, "/aerobat/map", "foxglove.Grid"},
    {Channel::kFrontiers, "/aerobat/frontiers", "foxglove.SceneUpdate"},
    {Channel::kCameraLeft, "/aerobat/camera/left", "foxglove.CompressedImage"},
    {Channel::kTaskStats, "/aerobat/task_stats", "aerobat.TaskStats"},
    {Channel::kEvents, "/aerobat/events", "foxglove.Log"},
}};

// ---- JSON Schema building blocks (draft 7), written from the field tables of Foxglove's
// schema documentation.

Json numberSchema() { return {{"type", "number"}}; }
Json integerSchema(double minimum) { return {{"type", "integer"}, {"minimum", minimum}}; }
Json stringSchema() { return {{"type", "string"}}; }
Json booleanSchema() { return {{"type", "boolean"}}; }
Json bytesSchema() { return {{"type", "string"}, {"contentEncoding", "base64"}}; }
Json arrayOf(Json items) { return {{"type", "array"}, {"items", std::move(items)}}; }

Json object(std::string_view title, Json properties, bool all_required = true) {
  Json required = Json::array();
  if (all_required) {
    for (const auto& [name, schema] : properties.items()) required.push_back(name);
  }
  Json o{{"title", title}, {"type", "object"}, {"properties", std::move(properties)}};
  if (!required.empty()) o["required"] = std::move(required);
  return o;
}

Json timeSchema() {
  return object("time", {{"sec", integerSchema(0)}, {"nsec", {{"type", "integer"}, {"minimum", 0},
                                                                {"maximum", 999999999}}}});
}
Json durationSchema() { return object("duration", {{"sec", {{"type", "integer"}}}, {"nsec", integerSchema(0)}}); }
Json vector3Schema() {
  return object("foxglove.Vector3", {{"x", numberSchema()}, {"y", numberSchema()}, {"z", numberSchema()}});
}
Json vector2Schema() { return object("foxglove.Vector2", {{"x", numberSchema()}, {"y", numberSchema()}}); }
Json quaternionSchema() {
  return object("foxglove.Quaternion",
                {{"x", numberSchema()}, {"y", numberSchema()}, {"z", numberSchema()}, {"w", numberSchema()}});
}
Json poseSchema() {
  return object("foxglove.Pose", {{"position", vector3Schema()}, {"orientation", quaternionSchema()}});
}
Json colorSchema() {
  return object("foxglove.Color",
                {{"r", numberSchema()}, {"g", numberSchema()}, {"b", numberSchema()}, {"a", numberSchema()}});
}

Json frameTransformSchema() {
  return object("foxglove.FrameTransform", {{"timestamp", timeSchema()},
                                            {"parent_frame_id", stringSchema()},
                                            {"child_frame_id", stringSchema()},
                                            {"translation", vector3Schema()},
                                            {"rotation", quaternionSchema()}});
}

Json poseInFrameSchema() {
  return object("foxglove.PoseInFrame",
                {{"timestamp", timeSchema()}, {"frame_id", stringSchema()}, {"pose", poseSchema()}});
}

Json sceneUpdateSchema() {
  const Json line = object("foxglove.LinePrimitive",
                           {{"type", {{"type", "integer"}, {"enum", {0, 1, 2}}}},  // LINE_STRIP, LINE_LOOP, LINE_LIST
                            {"pose", poseSchema()},
                            {"thickness", numberSchema()},
                            {"scale_invariant", booleanSchema()},
                            {"points", arrayOf(vector3Schema())},
                            {"color", colorSchema()},
                            {"colors", arrayOf(colorSchema())},
                            {"indices", arrayOf(integerSchema(0))}});
  const Json sized = object("foxglove.Primitive", {{"pose", poseSchema()}, {"size", vector3Schema()},
                                                   {"color", colorSchema()}});
  const Json entity = object("foxglove.SceneEntity",
                             {{"timestamp", timeSchema()},
                              {"frame_id", stringSchema()},
                              {"id", stringSchema()},
                              {"lifetime", durationSchema()},
                              {"frame_locked", booleanSchema()},
                              {"metadata", arrayOf(object("foxglove.KeyValuePair",
                                                          {{"key", stringSchema()}, {"value", stringSchema()}}))},
                              {"arrows", arrayOf({{"type", "object"}})},
                              {"cubes", arrayOf(sized)},
                              {"spheres", arrayOf(sized)},
                              {"cylinders", arrayOf({{"type", "object"}})},
                              {"lines", arrayOf(line)},
                              {"triangles", arrayOf({{"type", "object"}})},
                              {"texts", arrayOf({{"type", "object"}})},
                              {"models", arrayOf({{"type", "object"}})}},
                             false);
  const Json deletion = object("foxglove.SceneEntityDeletion",
                               {{"timestamp", timeSchema()},
                                {"type", {{"type", "integer"}, {"enum", {0, 1}}}},  // MATCHING_ID, ALL
                                {"id", stringSchema()}});
  return object("foxglove.SceneUpdate", {{"deletions", arrayOf(deletion)}, {"entities", arrayOf(entity)}});
}

Json gridSchema() {
  const Json field = object("foxglove.PackedElementField",
                            {{"name", stringSchema()},
                             {"offset", integerSchema(0)},
                             {"type", {{"type", "integer"}, {"minimum", 0}, {"maximum", 8}}}});  // NumericType
  return object("foxglove.Grid", {{"timestamp", timeSchema()},
                                  {"frame_id", stringSchema()},
                                  {"pose", poseSchema()},
                                  {"column_count", integerSchema(0)},
                                  {"cell_size", vector2Schema()},
                                  {"row_stride", integerSchema(0)},
                                  {"cell_stride", integerSchema(0)},
                                  {"fields", arrayOf(field)},
                                  {"data", bytesSchema()}});
}

Json compressedImageSchema() {
  return object("foxglove.CompressedImage", {{"timestamp", timeSchema()},
                                             {"frame_id", stringSchema()},
                                             {"data", bytesSchema()},
                                             {"format", stringSchema()}});
}

Json logSchema() {
  return object("foxglove.Log", {{"timestamp", timeSchema()},
                                 {"level", {{"type", "integer"}, {"enum", {0, 1, 2, 3, 4, 5}}}},
                                 {"message", stringSchema()},
                                 {"name", stringSchema()},
                                 {"file", stringSchema()},
                                 {"line", integerSchema(0)}});
}

Json nullableNumber() { return {{"type", {"number", "null"}}}; }

Json vehicleStateSchema() {
  return object("aerobat.VehicleState", {{"timestamp", timeSchema()},
                                         {"valid", booleanSchema()},
                                         {"position_m", vector3Schema()},
                                         {"euler_deg", object("aerobat.Euler", {{"roll", numberSchema()},
                                                                                {"pitch", numberSchema()},
                                                                                {"yaw", numberSchema()}})},
                                         {"deflection_deg", object("aerobat.Deflections",
                                                                   {{"aileron", numberSchema()},
                                                                    {"elevator", numberSchema()},
                                                                    {"rudder", numberSchema()}})},
                                         {"thrust_n", numberSchema()},
                                         {"velocity_body_mps", vector3Schema()},
                                         {"rate_body_dps", vector3Schema()},
                                         {"speed_mps", numberSchema()},
                                         {"clearance_m", nullableNumber()},
                                         {"goal_distance_m", nullableNumber()}});
}

Json covarianceSchema() {
  return object("aerobat.Covariance", {{"timestamp", timeSchema()},
                                       {"sigma_attitude_deg", vector3Schema()},
                                       {"sigma_velocity_mps", vector3Schema()},
                                       {"sigma_position_m", vector3Schema()}});
}

Json taskStatsSchema() {
  const Json task = object("aerobat.TaskStat", {{"rate_hz", numberSchema()},
                                                {"deadline_ms", numberSchema()},
                                                {"cycles", integerSchema(0)},
                                                {"deadline_misses", integerSchema(0)},
                                                {"overruns", integerSchema(0)},
                                                {"exec_p50_ms", numberSchema()},
                                                {"exec_p99_ms", numberSchema()},
                                                {"exec_max_ms", numberSchema()},
                                                {"jitter_p99_ms", numberSchema()}});
  return object("aerobat.TaskStats",
                {{"timestamp", timeSchema()},
                 {"tasks", {{"type", "object"}, {"additionalProperties", task}}}});
}

Json schemaOf(Channel c) {
  switch (c) {
    case Channel::kTf: return frameTransformSchema();
    case Channel::kTruthPose:
    case Channel::kEstimatePose: return poseInFrameSchema();
    case Channel::kTruthState:
    case Channel::kEstimateState: return vehicleStateSchema();
    case Channel::kCovariance: return covarianceSchema();
    case Channel::kTrajectory:
    case Channel::kSmoothedPath:
    case Channel::kFrontiers: return sceneUpdateSchema();
    case Channel::kMap: return gridSchema();
    case Channel::kCameraLeft: return compressedImageSchema();
    case Channel::kTaskStats: return taskStatsSchema();
    case Channel::kEvents: return logSchema();
    case Channel::kCount: break;
  }
  return Json::object();
}

// ---- message building blocks

/// Foxglove's time is unsigned: a time before the clock's zero is written as zero.
Json timeOf(core::TimeNs t_ns) {
  const core::TimeNs t = std::max<core::TimeNs>(t_ns, 0);
  return {{"sec", t / 1'000'000'000}, {"nsec", t % 1'000'000'000}};
}
Json vec3(const Eigen::Vector3d& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
Json quat(const Eigen::Quaterniond& q) { return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}; }
Json pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return {{"position", vec3(p)}, {"orientation", quat(q)}};
}
Json identityPose() { return pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()); }
Json color(Color c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }
/// NaN and infinities as null (JSON has no NaN).
Json numberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string base64(std::span<const std::uint8_t> bytes) {
  namespace b64 = boost::beast::detail::base64;
  std::string out(b64::encoded_size(bytes.size()), '\0');
  out.resize(b64::encode(out.data(), bytes.data(), bytes.size()));
  return out;
}

Json entity(core::TimeNs t_ns, std::string_view id) {
  return {{"timestamp", timeOf(t_ns)}, {"frame_id", kWorldFrame}, {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}},  // 0: until replaced
          {"frame_locked", false}, {"metadata", Json::array()}};
}

Json sceneUpdate(Json entity_json) {
  return {{"deletions", Json::array()}, {"entities", Json::array({std::move(entity_json)})}};
}

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace

std::span<const ChannelInfo> channels() noexcept { return kChannels; }

const ChannelInfo& channelInfo(Channel c) noexcept { return kChannels[static_cast<std::size_t>(c)]; }

const std::string& schemaText(Channel c) {
  static const std::array<std::string, kChannels.size()> texts = [] {
    std::array<std::string, kChannels.size()> out;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = schemaOf(static_cast<Channel>(i)).dump();
    return out;
  }();
  return texts[static_cast<std::size_t>(c)];
}

Eigen::Quaterniond attitude(const core::StateVector& x) {
  const Eigen::Vector3d euler = x.segment<3>(core::sx::kEuler);
  Eigen::Quaterniond q(core::eulerToRotation<double>(euler));
  q.normalize();
  return q;
}

std::string frameTransform(core::TimeNs t_ns, std::string_view parent, std::string_view child,
                           const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) {
  const Json j{{"timestamp", timeOf(t_ns)},
               {"parent_frame_id", parent},
               {"child_frame_id", child},
               {"translation", vec3(translation)},
               {"rotation", quat(rotation)}};
  return j.dump();
}

std::string gimbalCameraTransform(core::TimeNs t_ns, const core::StateVector& x) {
  const Eigen::Matrix3d R_BtoW = core::eulerToRotation<double>(Eigen::Vector3d(x.segment<3>(core::sx::kEuler)));
  const model::CameraPose left = model::StereoRig::leftPoseOfBody(R_BtoW, x.segment<3>(core::sx::kPos));
  Eigen::Quaterniond q_CtoB(R_BtoW.transpose() * left.R_CtoW);
  q_CtoB.normalize();
  const Eigen::Vector3d p_CinB = R_BtoW.transpose() * (left.p_CinW - x.segment<3>(core::sx::kPos));
  return frameTransform(t_ns, kBodyFrame, kCameraFrame, p_CinB, q_CtoB);
}

std::string poseInFrame(core::TimeNs t_ns, const core::StateVector& x) {
  const Json j{{"timestamp", timeOf(t_ns)},
               {"frame_id", kWorldFrame},
               {"pose", pose(x.segment<3>(core::sx::kPos), attitude(x))}};
  return j.dump();
}

std::string vehicleState(core::TimeNs t_ns, const core::StateVector& x, bool valid, double clearance_m,
                         double goal_distance_m) {
  const Eigen::Vector3d euler = x.segment<3>(core::sx::kEuler) * kRadToDeg;
  const Eigen::Vector3d defl = x.segment<3>(core::sx::kDefl) * kRadToDeg;
  const Json j{{"timestamp", timeOf(t_ns)},
               {"valid", valid},
               {"position_m", vec3(x.segment<3>(core::sx::kPos))},
               {"euler_deg", {{"roll", euler.x()}, {"pitch", euler.y()}, {"yaw", euler.z()}}},
               {"deflection_deg", {{"aileron", defl.x()}, {"elevator", defl.y()}, {"rudder", defl.z()}}},
               {"thrust_n", x[core::sx::kThrust]},
               {"velocity_body_mps", vec3(x.segment<3>(core::sx::kVel))},
               {"rate_body_dps", vec3(x.segment<3>(core::sx::kOmega) * kRadToDeg)},
               {"speed_mps", x.segment<3>(core::sx::kVel).norm()},
               {"clearance_m", numberOrNull(clearance_m)},
               {"goal_distance_m", numberOrNull(goal_distance_m)}};
  return j.dump();
}

std::string covariance(core::TimeNs t_ns, const Eigen::Matrix<double, 9, 1>& cov_diag) {
  const Eigen::Matrix<double, 9, 1> sigma = cov_diag.cwiseMax(0.0).cwiseSqrt();
  const Json j{{"timestamp", timeOf(t_ns)},
               {"sigma_attitude_deg", vec3(sigma.segment<3>(0) * kRadToDeg)},
               {"sigma_velocity_mps", vec3(sigma.segment<3>(3))},
               {"sigma_position_m", vec3(sigma.segment<3>(6))}};
  return j.dump();
}

std::string lineStrip(core::TimeNs t_ns, std::string_view id, std::span<const Eigen::Vector3d> points, Color c,
                      double thickness_m) {
  if (points.empty()) return Json{{"deletions", Json::array()}, {"entities", Json::array()}}.dump();
  Json pts = Json::array();
  for (const auto& p : points) pts.push_back(vec3(p));
  Json e = entity(t_ns, id);
  e["lines"] = Json::array({{{"type", 0},  // LINE_STRIP
                             {"pose", identityPose()},
                             {"thickness", thickness_m},
                             {"scale_invariant", false},
                             {"points", std::move(pts)},
                             {"color", color(c)},
                             {"colors", Json::array()},
                             {"indices", Json::array()}}});
  return sceneUpdate(std::move(e)).dump();
}

std::string grid(core::TimeNs t_ns, const GridView& g) {
  std::vector<std::uint8_t> data(g.cells.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::uint8_t c = g.cells[i];
    data[i] = c == 1 ? 0 : (c == 2 ? 100 : 50);
  }
  const Json j{{"timestamp", timeOf(t_ns)},
               {"frame_id", kWorldFrame},
               {"pose", pose(Eigen::Vector3d(g.origin_x, g.origin_y, g.z), Eigen::Quaterniond::Identity())},
               {"column_count", g.width},
               {"cell_size", {{"x", g.resolution}, {"y", g.resolution}}},
               {"row_stride", g.width},
               {"cell_stride", 1},
               {"fields", Json::array({{{"name", "occupancy"}, {"offset", 0}, {"type", 1}}})},  // UINT8
               {"data", base64(data)}};
  return j.dump();
}

std::string frontiers(core::TimeNs t_ns, std::span<const FrontierView> groups, double cell_size_m, double z) {
  Json e = entity(t_ns, "frontiers");
  Json cubes = Json::array();
  Json spheres = Json::array();
  const Json cell_size = vec3(Eigen::Vector3d(cell_size_m, cell_size_m, 0.05));
  const Json mean_size = vec3(Eigen::Vector3d::Constant(4.0 * cell_size_m));
  for (const auto& g : groups) {
    for (const auto& c : g.cells_W) {
      cubes.push_back({{"pose", pose(Eigen::Vector3d(c.x(), c.y(), z), Eigen::Quaterniond::Identity())},
                       {"size", cell_size},
                       {"color", color(kFrontierColor)}});
    }
    spheres.push_back({{"pose", pose(Eigen::Vector3d(g.mean_W.x(), g.mean_W.y(), z), Eigen::Quaterniond::Identity())},
                       {"size", mean_size},
                       {"color", color(kFrontierColor)}});
  }
  e["cubes"] = std::move(cubes);
  e["spheres"] = std::move(spheres);
  return sceneUpdate(std::move(e)).dump();
}

std::vector<std::uint8_t> encodeJpeg(int width, int height, int stride, std::span<const std::uint8_t> pixels,
                                     int quality) {
  if (width <= 0 || height <= 0 || stride < width ||
      pixels.size() < static_cast<std::size_t>(stride) * static_cast<std::size_t>(height)) {
    return {};
  }
  // The Mat only views the pixels; imencode reads them.
  const cv::Mat image(height, width, CV_8UC1, const_cast<std::uint8_t*>(pixels.data()),
                      static_cast<std::size_t>(stride));
  std::vector<std::uint8_t> jpeg;
  if (!cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality})) return {};
  return jpeg;
}

std::string compressedImage(core::TimeNs t_ns, std::span<const std::uint8_t> jpeg) {
  const Json j{{"timestamp", timeOf(t_ns)}, {"frame_id", kCameraFrame}, {"data", base64(jpeg)}, {"format", "jpeg"}};
  return j.dump();
}

std::string taskStats(core::TimeNs t_ns, std::span<const TaskStatView> tasks) {
  Json by_name = Json::object();
  for (const auto& s : tasks) {
    by_name[std::string(s.name)] = {{"rate_hz", s.rate_hz},
                                    {"deadline_ms", s.deadline_ms},
                                    {"cycles", s.cycles},
                                    {"deadline_misses", s.deadline_misses},
                                    {"overruns", s.overruns},
                                    {"exec_p50_ms", s.exec_p50_us * 1e-3},
                                    {"exec_p99_ms", s.exec_p99_us * 1e-3},
                                    {"exec_max_ms", s.exec_max_us * 1e-3},
                                    {"jitter_p99_ms", s.jitter_p99_us * 1e-3}};
  }
  const Json j{{"timestamp", timeOf(t_ns)}, {"tasks", std::move(by_name)}};
  return j.dump();
}

std::string log(const EventView& e) {
  constexpr int kInfo = 2, kWarning = 3, kError = 4;
  int level = kInfo;
  if (e.kind == "deadline_miss" || e.kind == "overrun" || e.kind == "infeasible_plan" || e.kind == "no_policy" ||
      e.kind == "fault" || e.kind == "queue_full" || e.kind == "timeout" || e.kind == "dds_unavailable") {
    level = kWarning;
  } else if (e.kind == "collision" || e.kind == "estimator_reset" || e.kind == "aborted") {
    level = kError;
  }
  std::string message(e.kind);
  if (e.cycle != 0) message += " cycle " + std::to_string(e.cycle);
  if (e.value != 0.0 && std::isfinite(e.value)) message += " value " + Json(e.value).dump();
  if (!e.detail.empty()) message += ": " + std::string(e.detail);
  const Json j{{"timestamp", timeOf(e.t_ns)},
               {"level", level},
               {"message", message},
               {"name", e.task.empty() ? std::string_view("aerobat") : e.task},
               {"file", ""},
               {"line", 0}};
  // Event texts are the stack's own, but a detail cut at its byte limit may end inside a
  // UTF-8 sequence: replace rather than throw.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

EventView eventView(const core::Event& e) {
  return {e.t_ns, core::eventKindName(e.kind), e.taskName(), e.cycle, e.value, e.detailText()};
}

}  // namespace aerobat::apps::foxglove
