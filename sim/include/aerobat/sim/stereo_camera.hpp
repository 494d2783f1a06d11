#pragma once
/// \file stereo_camera.hpp
/// Stereo camera renderer (thesis §3.2.2, §5.2.2; replaces the thesis' Gazebo plugin). Renders
/// both images of the gimballed rig (camera_rig.hpp) from the true world with textured walls,
/// floor and ceiling, plus the left camera's ground-truth depth and disparity.
///
/// Because the gimbal keeps the cameras level, every image column is one horizontal ray: the
/// renderer casts one exact 2D ray per column and resolves wall / floor / ceiling for each
/// pixel of the column analytically (walls are vertical, floor and ceiling horizontal). Texture
/// lookups use the mip level of the pixel footprint with extra taps along the stretched axis
/// (anisotropic filtering) to limit aliasing at grazing angles.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/random.hpp"
#include "aerobat/core/sensor_data.hpp"
#include "aerobat/model/camera_rig.hpp"
#include "aerobat/sim/sensor_options.hpp"
#include "aerobat/sim/surface_patch_mask.hpp"
#include "aerobat/sim/texture.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::sim {

/// Float image, row-major, row 0 at the top.
struct ImageF32 {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;

  ImageF32() = default;
  ImageF32(int w, int h, float fill = 0.0F)
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}
  [[nodiscard]] float at(int row, int col) const noexcept {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
};

/// Ground truth of the left camera for one rendered frame.
struct StereoTruth {
  ImageF32 depth;      ///< m along the optical axis (camera z) of the surface seen by each pixel
  ImageF32 disparity;  ///< px, b f / z (thesis eq. 2.4)
};

/// Renders stereo pairs of one world, textured as World::wallTexture() says (blank outside the
/// patches of a feature-poor world). Holds the world by reference (it must outlive the
/// camera), the textures and the pixel-noise generator.
/// Thread safety: not thread-safe (the noise generator and frame counter change with each
/// render); call from one thread, the sim task.
class StereoCamera {
 public:
  /// `seed` is the run seed; the camera draws from core::Rng::stream(seed, "camera").
  StereoCamera(const World& world, const CameraOptions& options, std::uint64_t seed);

  /// Render the pair for a vehicle at p_BinW with heading `yaw` (rad) into `frame` (buffers
  /// are reused), stamping header.t_sample_ns = t_sample_ns and the next sequence number.
  /// Fills `truth` (left camera) when given.
  void render(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_BinW, double yaw, core::StereoFrame& frame,
              StereoTruth* truth = nullptr);
  /// Convenience: a new frame, as it travels between tasks.
  [[nodiscard]] std::shared_ptr<core::StereoFrame> render(core::TimeNs t_sample_ns, const Eigen::Vector3d& p_BinW,
                                                          double yaw, StereoTruth* truth = nullptr);

  [[nodiscard]] const model::StereoRig& rig() const noexcept { return rig_; }
  [[nodiscard]] const CameraOptions& options() const noexcept { return options_; }

 private:
  static constexpr int kMaxTaps = 4;  ///< texture taps per pixel along the stretched axis
  /// One image column: a horizontal ray and what it sees on the walls.
  struct Column {
    Eigen::Vector2d h_W = Eigen::Vector2d::Zero();  ///< forward + xn * right (unnormalised)
    Eigen::Vector2d dir_W = Eigen::Vector2d::Zero();  ///< h_W normalised
    double inv_norm = 1.0;  ///< 1 / |h_W|
    double s_wall = 0.0;    ///< optical depth of the wall seen in this column, m
    int tap_x0[kMaxTaps] = {};  ///< wall texel columns and weights of each tap at `level`
    int tap_x1[kMaxTaps] = {};
    float tap_ax[kMaxTaps] = {};
    int taps = 1;
    int level = 0;
    float shade = 1.0F;
    Eigen::Vector2d hit_W = Eigen::Vector2d::Zero();  ///< wall point hit (feature-poor mask)
    double wall_u = 0.0;                              ///< its along-wall coordinate
    std::int64_t face_key = 0;                        ///< and face
  };
  void renderView(const model::CameraPose& pose, core::ImageU8& image, StereoTruth* truth);
  void traceColumns(const model::CameraPose& pose);
  void shadeRow(int row, const model::CameraPose& pose, std::uint8_t* out, float* depth, float* disparity);
  /// Textured wall grey at height z (m) in column c: its taps at its mip level, shaded.
  [[nodiscard]] float wallShade(const Column& c, double z) const noexcept;
  void addPixelNoise() noexcept;

  const World& world_;
  CameraOptions options_;
  model::StereoRig rig_;
  SurfaceTextures textures_;
  SurfacePatchMask mask_;  ///< feature-poor worlds: which surface points keep their texture
  float blank_wall_ = 0.0F;     ///< grey of blank surfaces: each texture's mean
  float blank_floor_ = 0.0F;
  float blank_ceiling_ = 0.0F;
  core::Rng rng_;
  std::vector<float> noise_table_;  ///< unit-variance Gaussian samples, indexed by random bits
  std::vector<Column> columns_;     ///< per-column ray results of the view being rendered
  std::vector<float> row_buffer_;
  std::uint64_t seq_ = 0;
};

/// Everything `aerobat render` writes: the pair plus the left camera's depth and disparity.
struct StereoRender {
  core::StereoFrame frame;
  StereoTruth truth;
};

/// One-shot render of the pair for a vehicle at p_BinW with heading `yaw` (rad), without a
/// persistent camera (builds the textures each call, a few ms). For tools and docs.
[[nodiscard]] StereoRender renderStereoPair(const World& world, const CameraOptions& options,
                                            const Eigen::Vector3d& p_BinW, double yaw, std::uint64_t seed = 0);

/// Disparity image scaled to 8 bits for viewing: grey = 255 * d / max_disparity_px (clamped).
[[nodiscard]] core::ImageU8 disparityToU8(const ImageF32& disparity, double max_disparity_px);

}  // namespace aerobat::sim
