#include "aerobat/sim/stereo_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerobat::sim {
namespace {

constexpr int kNoiseTableBits = 12;
constexpr double kMinDepth = 1e-6;  // m; keeps depth and disparity finite for a camera in a wall
constexpr float kShadeAlongY = 0.82F;  // walls facing +-y are darker: corners stand out

/// Offset (m) of a wall's texture along u, so different walls do not look alike.
double faceOffset(std::int64_t face_key, double period) noexcept {
  auto x = static_cast<std::uint64_t>(face_key) + 0x9E3779B97F4A7C15ULL;  // splitmix64
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53 * period;
}

std::uint8_t toU8(float v) noexcept { return static_cast<std::uint8_t>(std::clamp(v + 0.5F, 0.0F, 255.0F)); }

}  // namespace

StereoCamera::StereoCamera(const World& world, const CameraOptions& options, std::uint64_t seed)
    : world_(world),
      options_(options),
      rig_(options.geometry),
      textures_(SurfaceTextures::make()),
      mask_(world.wallTexture()),
      blank_wall_(textures_.wall.mean()),
      blank_floor_(textures_.floor.mean()),
      blank_ceiling_(textures_.ceiling.mean()),
      rng_(core::Rng::stream(seed, "camera")),
      columns_(static_cast<std::size_t>(options.geometry.width)),
      row_buffer_(static_cast<std::size_t>(options.geometry.width)) {
  // Standardised so the table itself has exactly zero mean and unit variance.
  std::vector<double> draws(std::size_t{1} << kNoiseTableBits);
  double sum = 0.0, sum_sq = 0.0;
  for (auto& v : draws) {
    v = rng_.normal();
    sum += v;
  }
  const double mean = sum / static_cast<double>(draws.size());
  for (const double v : draws) sum_sq += (v - mean) * (v - mean);
  const double inv_sd = 1.0 / std::sqrt(sum_sq / static_cast<double>(draws.size()));
  noise_table_.reserve(draws.size());
  for (const double v : draws) noise_table_.push_back(static_cast<float>((v - mean) * inv_sd));
}

void StereoCamera::render(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_BinW, double yaw, core::StereoFrame& frame,
                          StereoTruth* truth) {
  const model::PinholeIntrinsics& k = rig_.intrinsics();
  frame.header.t_sample_ns = t_sample_ns;
  frame.header.seq = seq_++;
  frame.fx = k.fx;
  frame.fy = k.fy;
  frame.cx = k.cx;
  frame.cy = k.cy;
  frame.baseline_m = rig_.baseline();
  const model::CameraPose left = model::StereoRig::leftPose(p_BinW, yaw);
  renderView(left, frame.left, truth);
  renderView(rig_.rightPose(p_BinW, yaw), frame.right, nullptr);
}

std::shared_ptr<core::StereoFrame> StereoCamera::render(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_BinW,
                                                        double yaw, StereoTruth* truth) {
  auto frame = std::make_shared<core::StereoFrame>();
  render(t_sample_ns, p_BinW, yaw, *frame, truth);
  return frame;
}

void StereoCamera::renderView(const model::CameraPose& pose, core::ImageU8& image, StereoTruth* truth) {
  const int w = options_.geometry.width;
  const int h = options_.geometry.height;
  if (image.width != w || image.height != h) image = core::ImageU8(w, h);
  float* depth = nullptr;
  float* disparity = nullptr;
  if (truth != nullptr) {
    if (truth->depth.width != w || truth->depth.height != h) truth->depth = ImageF32(w, h);
    if (truth->disparity.width != w || truth->disparity.height != h) truth->disparity = ImageF32(w, h);
    depth = truth->depth.pixels.data();
    disparity = truth->disparity.pixels.data();
  }
  traceColumns(pose);
  for (int row = 0; row < h; ++row) {
    const std::size_t off = static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
    shadeRow(row, pose, image.data() + off, depth != nullptr ? depth + off : nullptr,
             disparity != nullptr ? disparity + off : nullptr);
  }
}

void StereoCamera::traceColumns(const model::CameraPose& pose) {
  const model::PinholeIntrinsics& k = rig_.intrinsics();
  const Eigen::Vector2d fwd = pose.R_CtoW.col(2).head<2>();
  const Eigen::Vector2d right = pose.R_CtoW.col(0).head<2>();
  const Eigen::Vector2d origin = pose.p_CinW.head<2>();
  const double max_range = world_.diagonal() + 1.0;
  const Texture& wall = textures_.wall;
  for (int u = 0; u < options_.geometry.width; ++u) {
    Column& c = columns_[static_cast<std::size_t>(u)];
    const double xn = (u - k.cx) / k.fx;
    c.h_W = fwd + xn * right;
    c.inv_norm = 1.0 / std::sqrt(1.0 + xn * xn);
    c.dir_W = c.h_W * c.inv_norm;
    const RayHit2D hit = world_.raycast2D(origin, c.dir_W, max_range);
    c.s_wall = std::max(hit.distance * c.inv_norm, kMinDepth);
    c.shade = std::abs(hit.normal_W.y()) > 0.5 ? kShadeAlongY : 1.0F;
    c.hit_W = hit.point_W;
    c.wall_u = hit.wall_u;
    c.face_key = hit.face_key;
    // Pixel footprint on the wall: along u the column's angular width (1 / (fx (1 + xn^2)))
    // stretched by the incidence angle; along z simply s / fy.
    const double cos_inc = std::max(std::abs(c.dir_W.dot(hit.normal_W)), 0.05);
    const double foot_u = hit.distance * c.inv_norm * c.inv_norm / (k.fx * cos_inc);
    const double foot_z = c.s_wall / k.fy;
    c.taps = std::clamp(static_cast<int>(std::ceil(foot_u / foot_z)), 1, kMaxTaps);
    c.level = wall.levelFor(std::max(foot_z, foot_u / c.taps));
    const double u0 = hit.wall_u + faceOffset(hit.face_key, wall.periodU());
    const Texture::Level& lv = wall.level(c.level);
    for (int t = 0; t < c.taps; ++t) {
      Texture::Level::wrap(u0 + ((t + 0.5) / c.taps - 0.5) * foot_u, lv.inv_texel, lv.maskX(), c.tap_x0[t], c.tap_x1[t],
                           c.tap_ax[t]);
    }
  }
}

void StereoCamera::shadeRow(int row, const model::CameraPose& pose, std::uint8_t* out, float* depth, float* disparity) {
  const model::PinholeIntrinsics& k = rig_.intrinsics();
  const double cam_z = pose.p_CinW.z();
  const double ceiling_z = world_.wallHeight();
  const double yn = (row - k.cy) / k.fy;  // camera y is down: yn > 0 looks at the floor
  const bool floor_row = yn > 0.0;
  const double plane_dz = floor_row ? cam_z : ceiling_z - cam_z;  // camera height above the plane
  const double s_plane = yn != 0.0 && plane_dz > 0.0 ? plane_dz / std::abs(yn) : std::numeric_limits<double>::infinity();
  const Texture& plane_tex = floor_row ? textures_.floor : textures_.ceiling;
  // Plane footprint: across the ray s / fx, along it ds/drow = s^2 / (dz fy).
  const double foot_minor = s_plane / k.fx;
  const double foot_major = s_plane * s_plane / (std::max(plane_dz, kMinDepth) * k.fy);
  int plane_taps = 1;
  int plane_level = 0;
  if (std::isfinite(s_plane)) {
    plane_taps = std::clamp(static_cast<int>(std::ceil(foot_major / foot_minor)), 1, kMaxTaps);
    plane_level = plane_tex.levelFor(std::max(foot_minor, foot_major / plane_taps));
  }
  const Eigen::Vector2d origin = pose.p_CinW.head<2>();
  const double bf = rig_.baseline() * k.fx;
  const bool masked = mask_.active();
  const float blank_plane = floor_row ? blank_floor_ : blank_ceiling_;
  for (int u = 0; u < options_.geometry.width; ++u) {
    const Column& c = columns_[static_cast<std::size_t>(u)];
    float v = 0.0F;
    double s = 0.0;
    if (c.s_wall <= s_plane) {
      s = c.s_wall;
      const double z = std::clamp(cam_z - yn * s, 0.0, ceiling_z);
      if (masked && !mask_.wallTextured(c.face_key, c.wall_u, Eigen::Vector3d(c.hit_W.x(), c.hit_W.y(), z))) {
        v = blank_wall_ * c.shade;
      } else {
        v = wallShade(c, z);
      }
    } else {
      s = s_plane;
      const Eigen::Vector2d p = origin + s * c.h_W;
      if (masked && !mask_.planeTextured(!floor_row, Eigen::Vector3d(p.x(), p.y(), floor_row ? 0.0 : ceiling_z))) {
        v = blank_plane;
      } else {
        const double step = foot_major / (plane_taps * c.inv_norm);
        for (int t = 0; t < plane_taps; ++t) {
          const Eigen::Vector2d q = p + ((t + 0.5) - 0.5 * plane_taps) * step * c.dir_W;
          v += plane_tex.sample(q.x(), q.y(), plane_level);
        }
        v /= static_cast<float>(plane_taps);
      }
    }
    row_buffer_[static_cast<std::size_t>(u)] = v;
    if (depth != nullptr) {
      depth[u] = static_cast<float>(s);
      disparity[u] = static_cast<float>(bf / s);
    }
  }
  if (options_.pixel_noise_sigma > 0.0) addPixelNoise();
  for (int u = 0; u < options_.geometry.width; ++u) out[u] = toU8(row_buffer_[static_cast<std::size_t>(u)]);
}

float StereoCamera::wallShade(const Column& c, double z) const noexcept {
  const Texture::Level& lv = textures_.wall.level(c.level);
  int y0 = 0, y1 = 0;
  float ay = 0.0F;
  Texture::Level::wrap(z, lv.inv_texel, lv.maskY(), y0, y1, ay);
  const float* r0 = lv.row(y0);
  const float* r1 = lv.row(y1);
  float v = 0.0F;
  for (int t = 0; t < c.taps; ++t) v += lv.blend(c.tap_x0[t], c.tap_x1[t], c.tap_ax[t], r0, r1, ay);
  return v * (c.shade / static_cast<float>(c.taps));
}

void StereoCamera::addPixelNoise() noexcept {
  // Approximately Gaussian: samples from a fixed table of 4096 standardised normal draws,
  // indexed by 12-bit chunks of the generator's output (five per draw): far cheaper per
  // pixel than Box-Muller, and still seeded and deterministic.
  const auto sigma = static_cast<float>(options_.pixel_noise_sigma);
  constexpr std::uint64_t kMask = (std::uint64_t{1} << kNoiseTableBits) - 1;
  std::uint64_t bits = 0;
  int left = 0;
  for (float& v : row_buffer_) {
    if (left == 0) {
      bits = rng_.next();
      left = 64 / kNoiseTableBits;
    }
    v += sigma * noise_table_[bits & kMask];
    bits >>= kNoiseTableBits;
    --left;
  }
}

StereoRender renderStereoPair(const World& world, const CameraOptions& options, const Eigen::Vector3d& p_BinW,
                              double yaw, std::uint64_t seed) {
  StereoCamera camera(world, options, seed);
  StereoRender r;
  camera.render(0, p_BinW, yaw, r.frame, &r.truth);
  return r;
}

core::ImageU8 disparityToU8(const ImageF32& disparity, double max_disparity_px) {
  core::ImageU8 img(disparity.width, disparity.height);
  const double scale = max_disparity_px > 0.0 ? 255.0 / max_disparity_px : 0.0;
  for (std::size_t i = 0; i < disparity.pixels.size(); ++i) {
    img.pixels[i] = static_cast<std::uint8_t>(std::clamp(disparity.pixels[i] * scale + 0.5, 0.0, 255.0));
  }
  return img;
}

}  // namespace aerobat::sim
