#include "aerobat/estimation/stereo_front_end.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace aerobat::estimation {
namespace {

/// A grey image as a cv::Mat header over its buffer (no copy; OpenCV only reads it).
cv::Mat wrap(const core::ImageU8& img) {
  return {img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.data()), img.stride()};
}

struct Track {
  std::int64_t id = -1;
  cv::Point2f left;
  cv::Point2f right;
  float disparity = 0.0F;  ///< of the last stereo match, px
  int length = 1;
};

}  // namespace

struct StereoFrontEnd::Impl {
  FrontEndOptions o;
  cv::Size win;         ///< temporal KLT window
  cv::Size stereo_win;  ///< stereo KLT window
  cv::Size pyr_win;     ///< the larger of the two: sets the pyramid padding
  cv::TermCriteria criteria;
  std::vector<cv::Mat> prev_pyr;  ///< left pyramid of the previous frame
  std::vector<Track> tracks;
  std::int64_t next_id = 0;
  FrontEndStats stats;
  // Scratch buffers, reused frame to frame.
  std::vector<cv::Point2f> pts0, pts1, pts_back;
  std::vector<std::uint8_t> status, status_back;
  std::vector<float> errors;
  cv::Mat mask;

  explicit Impl(const FrontEndOptions& options)
      : o(options),
        win(options.klt_window_px, options.klt_window_px),
        stereo_win(options.stereo_window_px, options.stereo_window_px),
        pyr_win(std::max(options.klt_window_px, options.stereo_window_px),
                std::max(options.klt_window_px, options.stereo_window_px)),
        criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, options.klt_max_iterations, 0.01) {}

  [[nodiscard]] bool inside(const cv::Point2f& p, const cv::Size& size) const {
    const float b = static_cast<float>(o.border_px);
    return p.x >= b && p.y >= b && p.x <= static_cast<float>(size.width - 1) - b &&
           p.y <= static_cast<float>(size.height - 1) - b;
  }

  void trackTemporal(const std::vector<cv::Mat>& cur_pyr, const cv::Size& size);
  void rejectRansac(const std::vector<cv::Point2f>& prev_left);
  /// Stereo match of the tracked features in the new pair; tracks without one end.
  void rematchStereo(const std::vector<cv::Mat>& left_pyr, const std::vector<cv::Mat>& right_pyr, const cv::Size& size);
  /// FAST corners in grid cells below their quota, away from tracked features (mask).
  std::vector<cv::Point2f> findCorners(const cv::Mat& left);
  /// Stereo-match `candidates` (left points with disparity guesses in `guess`); writes the right
  /// points and returns which succeeded.
  std::vector<bool> matchStereo(const std::vector<cv::Mat>& left_pyr, const std::vector<cv::Mat>& right_pyr,
                                const std::vector<cv::Point2f>& left, const std::vector<float>& guess,
                                std::vector<cv::Point2f>& right, const cv::Size& size);
  void detect(const cv::Mat& left, const std::vector<cv::Mat>& left_pyr, const std::vector<cv::Mat>& right_pyr);
};

void StereoFrontEnd::Impl::trackTemporal(const std::vector<cv::Mat>& cur_pyr, const cv::Size& size) {
  pts0.clear();
  for (const Track& t : tracks) pts0.push_back(t.left);
  pts1 = pts0;  // initial guess: no motion
  cv::calcOpticalFlowPyrLK(prev_pyr, cur_pyr, pts0, pts1, status, errors, win, o.klt_levels, criteria,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<bool> keep(tracks.size(), true);
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (status[i] == 0 || !inside(pts1[i], size)) {
      keep[i] = false;
      ++stats.lost_klt;
    }
  }
  if (o.backward_check_px > 0.0) {
    pts_back = pts0;
    cv::calcOpticalFlowPyrLK(cur_pyr, prev_pyr, pts1, pts_back, status_back, errors, win, o.klt_levels, criteria,
                             cv::OPTFLOW_USE_INITIAL_FLOW);
    const double tol2 = o.backward_check_px * o.backward_check_px;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      if (!keep[i]) continue;
      const cv::Point2f d = pts_back[i] - pts0[i];
      if (status_back[i] == 0 || d.dot(d) > tol2) {
        keep[i] = false;
        ++stats.lost_backward;
      }
    }
  }
  std::vector<Track> kept;
  std::vector<cv::Point2f> prev_left;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (!keep[i]) continue;
    Track t = tracks[i];
    t.left = pts1[i];
    ++t.length;
    kept.push_back(t);
    prev_left.push_back(pts0[i]);
  }
  tracks.swap(kept);
  if (o.use_ransac) rejectRansac(prev_left);
}

void StereoFrontEnd::Impl::rejectRansac(const std::vector<cv::Point2f>& prev_left) {
  constexpr std::size_t kMinPoints = 12;  // 8-point model plus margin
  if (tracks.size() < kMinPoints) return;
  std::vector<cv::Point2f> cur;
  cur.reserve(tracks.size());
  for (const Track& t : tracks) cur.push_back(t.left);
  // Skip when the image hardly moved: the fundamental matrix is then undetermined.
  double motion = 0.0;
  for (std::size_t i = 0; i < cur.size(); ++i) motion += cv::norm(cur[i] - prev_left[i]);
  if (motion / static_cast<double>(cur.size()) < 1.0) return;
  std::vector<std::uint8_t> inliers;
  const cv::Mat F = cv::findFundamentalMat(prev_left, cur, cv::FM_RANSAC, o.ransac_threshold_px, 0.99, inliers);
  if (F.empty() || inliers.size() != tracks.size()) return;
  std::vector<Track> kept;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (inliers[i] != 0) {
      kept.push_back(tracks[i]);
    } else {
      ++stats.lost_ransac;
    }
  }
  tracks.swap(kept);
}

void StereoFrontEnd::Impl::rematchStereo(const std::vector<cv::Mat>& left_pyr, const std::vector<cv::Mat>& right_pyr,
                                         const cv::Size& size) {
  // Seeded with each track's previous disparity.
  std::vector<cv::Point2f> pts, rights;
  std::vector<float> guess;
  for (const Track& t : tracks) {
    pts.push_back(t.left);
    guess.push_back(t.disparity);
  }
  const std::vector<bool> ok = matchStereo(left_pyr, right_pyr, pts, guess, rights, size);
  std::vector<Track> kept;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (!ok[i]) {
      ++stats.lost_stereo;
      continue;
    }
    Track t = tracks[i];
    t.right = rights[i];
    t.disparity = t.left.x - t.right.x;
    kept.push_back(t);
  }
  tracks.swap(kept);
}

std::vector<bool> StereoFrontEnd::Impl::matchStereo(const std::vector<cv::Mat>& left_pyr,
                                                    const std::vector<cv::Mat>& right_pyr,
                                                    const std::vector<cv::Point2f>& left,
                                                    const std::vector<float>& guess,
                                                    std::vector<cv::Point2f>& right, const cv::Size& size) {
  std::vector<bool> ok(left.size(), false);
  if (left.empty()) return ok;
  right.resize(left.size());
  for (std::size_t i = 0; i < left.size(); ++i) right[i] = {left[i].x - guess[i], left[i].y};
  cv::calcOpticalFlowPyrLK(left_pyr, right_pyr, left, right, status, errors, stereo_win, o.klt_levels, criteria,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point2f> back = left;
  if (o.backward_check_px > 0.0) {
    cv::calcOpticalFlowPyrLK(right_pyr, left_pyr, right, back, status_back, errors, stereo_win, o.klt_levels,
                             criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  }
  const double tol2 = o.backward_check_px * o.backward_check_px;
  for (std::size_t i = 0; i < left.size(); ++i) {
    if (status[i] == 0 || !inside(right[i], size)) continue;
    const double disparity = left[i].x - right[i].x;
    if (std::fabs(left[i].y - right[i].y) > o.stereo_max_dv_px) continue;
    if (disparity < o.min_disparity_px || disparity > o.max_disparity_px) continue;
    if (o.backward_check_px > 0.0) {
      const cv::Point2f d = back[i] - left[i];
      if (status_back[i] == 0 || d.dot(d) > tol2) continue;
    }
    ok[i] = true;
  }
  return ok;
}

std::vector<cv::Point2f> StereoFrontEnd::Impl::findCorners(const cv::Mat& left) {
  const int cells = o.grid_rows * o.grid_cols;
  const int per_cell = (o.max_features + cells - 1) / cells;
  const int radius = static_cast<int>(std::lround(o.min_feature_distance_px));
  mask.create(left.size(), CV_8UC1);
  mask.setTo(255);
  std::vector<int> count(static_cast<std::size_t>(cells), 0);
  for (const Track& t : tracks) {
    cv::circle(mask, t.left, radius, cv::Scalar(0), cv::FILLED);
    const int cx = std::clamp(static_cast<int>(t.left.x) * o.grid_cols / left.cols, 0, o.grid_cols - 1);
    const int cy = std::clamp(static_cast<int>(t.left.y) * o.grid_rows / left.rows, 0, o.grid_rows - 1);
    ++count[static_cast<std::size_t>(cy * o.grid_cols + cx)];
  }
  std::vector<cv::Point2f> fresh;
  std::vector<cv::KeyPoint> kps;
  for (int r = 0; r < o.grid_rows; ++r) {
    for (int c = 0; c < o.grid_cols; ++c) {
      const int need = per_cell - count[static_cast<std::size_t>(r * o.grid_cols + c)];
      if (need <= 0) continue;
      const int x0 = c * left.cols / o.grid_cols, x1 = (c + 1) * left.cols / o.grid_cols;
      const int y0 = r * left.rows / o.grid_rows, y1 = (r + 1) * left.rows / o.grid_rows;
      kps.clear();
      cv::FAST(left(cv::Rect(x0, y0, x1 - x0, y1 - y0)), kps, o.fast_threshold, true);
      std::sort(kps.begin(), kps.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
        if (a.response != b.response) return a.response > b.response;
        return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;  // deterministic ties
      });
      int taken = 0;
      for (const cv::KeyPoint& kp : kps) {
        if (taken >= need) break;
        const cv::Point2f p(kp.pt.x + static_cast<float>(x0), kp.pt.y + static_cast<float>(y0));
        if (!inside(p, left.size()) || mask.at<std::uint8_t>(cvRound(p.y), cvRound(p.x)) == 0) continue;
        cv::circle(mask, p, radius, cv::Scalar(0), cv::FILLED);
        fresh.push_back(p);
        ++taken;
      }
    }
  }
  return fresh;
}

void StereoFrontEnd::Impl::detect(const cv::Mat& left, const std::vector<cv::Mat>& left_pyr,
                                  const std::vector<cv::Mat>& right_pyr) {
  std::vector<cv::Point2f> fresh = findCorners(left);
  if (fresh.empty()) return;
  // Sub-pixel corner positions make the stereo and temporal matches more repeatable.
  cv::cornerSubPix(left, fresh, cv::Size(3, 3), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.01));
  std::vector<cv::Point2f> right;
  const std::vector<float> zero(fresh.size(), 0.0F);
  const std::vector<bool> ok = matchStereo(left_pyr, right_pyr, fresh, zero, right, left.size());
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    if (!ok[i]) {
      ++stats.detect_rejected;
      continue;
    }
    Track t;
    t.id = next_id++;
    t.left = fresh[i];
    t.right = right[i];
    t.disparity = t.left.x - t.right.x;
    tracks.push_back(t);
    ++stats.detected;
  }
}

StereoFrontEnd::StereoFrontEnd(const FrontEndOptions& options) : impl_(std::make_unique<Impl>(options)) {}
StereoFrontEnd::~StereoFrontEnd() = default;
StereoFrontEnd::StereoFrontEnd(StereoFrontEnd&&) noexcept = default;
StereoFrontEnd& StereoFrontEnd::operator=(StereoFrontEnd&&) noexcept = default;

const FrontEndStats& StereoFrontEnd::lastStats() const noexcept { return impl_->stats; }
const FrontEndOptions& StereoFrontEnd::options() const noexcept { return impl_->o; }

void StereoFrontEnd::reset() {
  impl_->tracks.clear();
  impl_->prev_pyr.clear();
}

FeatureFrame StereoFrontEnd::process(const core::StereoFrame& frame) {
  FeatureFrame out;
  process(frame, out);
  return out;
}

void StereoFrontEnd::process(const core::StereoFrame& frame, FeatureFrame& out) {
  Impl& m = *impl_;
  m.stats = FrontEndStats{};
  out.header = frame.header;
  out.intrinsics.fx = frame.fx;
  out.intrinsics.fy = frame.fy;
  out.intrinsics.cx = frame.cx;
  out.intrinsics.cy = frame.cy;
  out.intrinsics.baseline_m = frame.baseline_m;
  out.features.clear();
  if (frame.left.empty() || frame.right.empty()) return;

  const cv::Mat left = wrap(frame.left);
  const cv::Mat right = wrap(frame.right);
  std::vector<cv::Mat> left_pyr, right_pyr;
  // No reuse of the input buffers: the left pyramid outlives the frame.
  cv::buildOpticalFlowPyramid(left, left_pyr, m.pyr_win, m.o.klt_levels, true, cv::BORDER_REFLECT_101,
                              cv::BORDER_CONSTANT, false);
  cv::buildOpticalFlowPyramid(right, right_pyr, m.pyr_win, m.o.klt_levels, true, cv::BORDER_REFLECT_101,
                              cv::BORDER_CONSTANT, false);

  if (!m.prev_pyr.empty() && !m.tracks.empty()) {
    m.trackTemporal(left_pyr, left.size());
    m.stats.tracked = static_cast<int>(m.tracks.size());
    m.rematchStereo(left_pyr, right_pyr, left.size());
  } else {
    m.tracks.clear();
  }
  if (static_cast<int>(m.tracks.size()) < m.o.max_features) m.detect(left, left_pyr, right_pyr);
  m.prev_pyr = std::move(left_pyr);

  out.features.reserve(m.tracks.size());
  for (const Track& t : m.tracks) {
    StereoFeature f;
    f.id = t.id;
    f.uv_left = {t.left.x, t.left.y};
    f.uv_right = {t.right.x, t.right.y};
    f.track_length = t.length;
    out.features.push_back(f);
  }
  m.stats.features = static_cast<int>(out.features.size());
}

}  // namespace aerobat::estimation
