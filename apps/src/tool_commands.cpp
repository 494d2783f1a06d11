#include "aerobat/apps/tool_commands.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "aerobat/apps/atomic_file.hpp"
#include "aerobat/apps/run_outputs.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/trim.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::apps {
namespace {

/// Encoded by the file's extension, written whole or not at all (AtomicFile).
void writeImage(const std::filesystem::path& p, const cv::Mat& m) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(p.extension().string(), m, bytes)) throw std::runtime_error("cannot encode " + p.string());
  writeFileAtomically(p, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

cv::Mat wrap(const core::ImageU8& img) {
  // No copy: the core image's buffer viewed as a cv::Mat.
  return cv::Mat(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.data()), img.stride());
}

}  // namespace

int renderCommand(const RenderArgs& args) {
  const sim::World world = sim::World::loadFile(args.world);
  core::ConfigNode camera_cfg = core::ConfigNode::parse("{}", "--set");
  for (const auto& s : args.sets) {
    if (s.rfind("camera.", 0) != 0) throw core::ConfigError("--set " + s + ": render takes camera.* keys only");
    camera_cfg.applyOverride(s.substr(7));
  }
  const sim::CameraOptions options = sim::CameraOptions::fromConfig(camera_cfg);
  camera_cfg.rejectUnknownKeys();
  const Eigen::Vector3d p(args.x, args.y, args.z);
  if (world.collides(p, 0.01)) {
    throw core::ConfigError("--pose: (" + std::to_string(args.x) + ", " + std::to_string(args.y) + ", " +
                            std::to_string(args.z) + ") is inside a wall, the floor or the ceiling of " + args.world);
  }
  const std::filesystem::path out(args.out_dir);
  prepareOutputDir(out);
  const sim::StereoRender r = sim::renderStereoPair(world, options, p, args.yaw);
  writeImage(out / "left.png", wrap(r.frame.left));
  writeImage(out / "right.png", wrap(r.frame.right));
  const auto& d = r.truth.depth;
  cv::Mat depth_mm(d.height, d.width, CV_16UC1);
  for (int row = 0; row < d.height; ++row) {
    for (int col = 0; col < d.width; ++col) {
      depth_mm.at<std::uint16_t>(row, col) =
          static_cast<std::uint16_t>(std::min(65535.0, std::max(0.0, 1000.0 * d.at(row, col))));
    }
  }
  writeImage(out / "depth.png", depth_mm);
  const auto& disp = r.truth.disparity;
  const cv::Mat disp_f(disp.height, disp.width, CV_32FC1, const_cast<float*>(disp.pixels.data()));
  writeImage(out / "disparity.tiff", disp_f);
  const double max_disp = r.frame.baseline_m * r.frame.fx / 0.5;  // nearest shown: 0.5 m
  writeImage(out / "disparity.png", wrap(sim::disparityToU8(disp, max_disp)));
  std::printf("rendered %dx%d pair at (%.2f, %.2f, %.2f) yaw %.2f: %s/{left,right,depth,disparity}.png\n",
              r.frame.left.width, r.frame.left.height, args.x, args.y, args.z, args.yaw, args.out_dir.c_str());
  return 0;
}

int trimCommand(const TrimArgs& args) {
  const model::AirframeParams params = model::loadAirframe(args.airframe);
  const model::TrimResult trim = model::trimLevelFlight(params, args.speed_mps);
  std::printf("%s", model::formatTrim(trim).c_str());
  return trim.success ? 0 : 1;
}

}  // namespace aerobat::apps
