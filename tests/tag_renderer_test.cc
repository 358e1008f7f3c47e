// Tests of the tag renderer: what libapriltag finds in the rendered frames
// must be the truth, to a fraction of a pixel.
#include "pushlab/synth/tag_renderer.h"

#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "pushlab/tag/tag_family.h"
#include "pushlab/track/tag_family.h"

namespace pushlab {
namespace {

// libapriltag reports pixel centres at (0.5, 0.5), OpenCV at (0, 0): found
// empirically (mean corner offset, see CornerAccuracy) and asserted there.
constexpr double kAprilTagPixelOffset = 0.5;

CameraModel thesis_camera(bool distorted) {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  // Principal point off the image centre so a convention error shows.
  camera.camera_matrix = cv::Matx33d(600, 0, 322.3, 0, 601.5, 237.8, 0, 0, 1);
  if (distorted) camera.distortion = {-0.12, 0.05, 0.0012, -0.0009, 0.0};
  return camera;
}

struct Detection {
  int id = -1;
  std::array<cv::Point2d, 4> p;  // libapriltag convention, det->p order
  bool has_pose = false;
  cv::Matx33d r;
  cv::Vec3d t;
};

class Detector {
 public:
  // Large families get 1 corrected bit: libapriltag's 2-bit decode table
  // for tagStandard52h13 takes tens of seconds to build.
  explicit Detector(const std::string& family, float decimate = 1)
      : family_(family), td_(apriltag_detector_create()) {
    apriltag_detector_add_family_bits(td_, family_.get(),
                                      family_.code_count() > 5000 ? 1 : 2);
    td_->quad_decimate = decimate;
    td_->refine_edges = true;
    td_->nthreads = 1;
  }
  ~Detector() { apriltag_detector_destroy(td_); }

  // With tag_size > 0, also runs estimate_tag_pose (libapriltag's pixel
  // convention for the principal point).
  std::vector<Detection> detect(const cv::Mat1b& image,
                                const CameraModel* camera = nullptr,
                                double tag_size = 0) const {
    image_u8_t im{image.cols, image.rows, static_cast<int32_t>(image.step[0]),
                  const_cast<uint8_t*>(image.ptr<uint8_t>())};
    zarray_t* dets = apriltag_detector_detect(td_, &im);
    std::vector<Detection> out;
    for (int k = 0; k < zarray_size(dets); ++k) {
      apriltag_detection_t* det;
      zarray_get(dets, k, &det);
      Detection d;
      d.id = det->id;
      for (int c = 0; c < 4; ++c) d.p[c] = {det->p[c][0], det->p[c][1]};
      if (camera != nullptr && tag_size > 0) {
        apriltag_detection_info_t info{det,
                                       tag_size,
                                       camera->fx(),
                                       camera->fy(),
                                       camera->cx() + kAprilTagPixelOffset,
                                       camera->cy() + kAprilTagPixelOffset};
        apriltag_pose_t pose;
        estimate_tag_pose(&info, &pose);
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) d.r(i, j) = MATD_EL(pose.R, i, j);
          d.t[i] = MATD_EL(pose.t, i, 0);
        }
        // matd_destroy is not exported; a matd_t is one malloc'd block.
        std::free(pose.R);
        std::free(pose.t);
        d.has_pose = true;
      }
      out.push_back(d);
    }
    apriltag_detections_destroy(dets);
    return out;
  }

 private:
  TagFamily family_;
  apriltag_detector_t* td_;
};

const Detection* find_id(const std::vector<Detection>& dets, int id) {
  for (const Detection& d : dets) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

// Random thesis pose: tilt up to 10 deg about a random in-plane axis, any
// yaw, a few cm of translation around 0.24 m.
TagPlacement random_tag(std::mt19937_64& rng, int id = 7) {
  std::uniform_real_distribution<double> uni(0, 1);
  TagPlacement tag;
  tag.id = id;
  tag.size_m = 0.040;
  const double yaw = 2 * CV_PI * uni(rng);
  const double tilt = 10.0 * CV_PI / 180 * uni(rng);
  const double axis = 2 * CV_PI * uni(rng);
  cv::Matx33d r_yaw, r_tilt;
  cv::Rodrigues(cv::Vec3d(0, 0, yaw), r_yaw);
  cv::Rodrigues(cv::Vec3d(std::cos(axis), std::sin(axis), 0) * tilt, r_tilt);
  cv::Rodrigues(r_tilt * r_yaw, tag.rvec);
  tag.tvec = {0.06 * uni(rng) - 0.03, 0.04 * uni(rng) - 0.02,
              0.22 + 0.04 * uni(rng)};
  return tag;
}

Photometry thesis_photometry(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(-1, 1);
  Photometry ph;
  ph.gain = 1.0 + 0.15 * uni(rng);
  ph.gradient = {0.2 * uni(rng), 0.2 * uni(rng)};
  ph.blur_sigma_px = 0.6;
  ph.noise_sigma = 2.0;
  return ph;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

double rotation_angle_deg(const cv::Matx33d& a, const cv::Matx33d& b) {
  cv::Vec3d rv;
  cv::Rodrigues(a.t() * b, rv);
  return cv::norm(rv) * 180 / CV_PI;
}

// The template the renderer paints and the refinement aligns.
TEST(TagTemplate, MatchesLibapriltagGeometryForEveryFamily) {
  const TagTemplate p = make_tag_template(TagFamily("tag36h11"), 0);
  ASSERT_EQ(p.total_width, 10);
  ASSERT_EQ(p.width_at_border, 8);
  ASSERT_EQ(p.border_start, 1);
  EXPECT_DOUBLE_EQ(p.cell_size(0.04), 0.005);
  for (int i = 0; i < 10; ++i) {
    // White outer ring, black 8x8 border ring inside it.
    EXPECT_EQ(p.cells(0, i), 1);
    EXPECT_EQ(p.cells(9, i), 1);
    EXPECT_EQ(p.cells(i, 0), 1);
    if (i >= 1 && i <= 8) {
      EXPECT_EQ(p.cells(1, i), 0);
      EXPECT_EQ(p.cells(8, i), 0);
      EXPECT_EQ(p.cells(i, 8), 0);
    }
  }
  for (const std::string& name : tag_family_names()) {
    const TagFamily family(name);
    const TagTemplate q = make_tag_template(family, 1);
    EXPECT_EQ(family.name(), name);
    EXPECT_EQ(q.cells.rows, q.total_width) << name;
    EXPECT_EQ(q.border_start * 2 + q.width_at_border, q.total_width) << name;
    // Only the circle families have transparent cells.
    const bool has_undefined = cv::countNonZero(q.cells == -1) > 0;
    EXPECT_EQ(has_undefined,
              name.rfind("tagCircle", 0) == 0 || name == "tagCustom48h12")
        << name;
  }
  EXPECT_EQ(tag_family_names().size(), 9u);
  EXPECT_THROW(TagFamily("tag36h12"), std::invalid_argument);
  const TagFamily tag36h11("tag36h11");
  EXPECT_THROW(make_tag_template(tag36h11, 587), std::invalid_argument);
  EXPECT_THROW(make_tag_template(tag36h11, -1), std::invalid_argument);
  try {
    TagFamily unknown("DICT_APRILTAG_36h11");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DICT_APRILTAG_36h11"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("tag36h11"), std::string::npos);
  }
}

// Per-pixel box filter against exact polygon clipping (no distortion), on
// the quad edge where the black ring meets the white ring.
TEST(TagRenderer, PixelsAreExactAreaCoverage) {
  const CameraModel camera = thesis_camera(false);
  const TagRenderer renderer(camera);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    TagScene scene;
    scene.object_tag = random_tag(rng);
    cv::Mat1f mask;
    const cv::Mat1f albedo = renderer.render_albedo(scene, &mask);
    const auto c = project_tag_corners(camera, scene.object_tag);
    std::vector<cv::Point2f> quad(c.begin(), c.end());
    const double area = std::abs(cv::contourArea(quad));
    const cv::Moments m = cv::moments(mask);
    std::vector<cv::Point2f> q = quad;
    const cv::Moments mq = cv::moments(q);
    EXPECT_NEAR(m.m00, area, 1e-3 * area);
    EXPECT_NEAR(m.m10 / m.m00, mq.m10 / mq.m00, 0.01);
    EXPECT_NEAR(m.m01 / m.m00, mq.m01 / mq.m00, 0.01);

    // Pixels straddling only the outer quad edge: albedo = white - (white -
    // black) * area(pixel & quad).
    const double cell_px = std::sqrt(area) / 8;
    double max_err = 0, sum_err = 0;
    int n = 0;
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const double d = cv::pointPolygonTest(q, cv::Point2f(u, v), true);
        if (std::abs(d) > 1.0 || std::abs(d) > cell_px - 2) continue;
        const std::vector<cv::Point2f> pixel = {{u - 0.5f, v - 0.5f},
                                                {u + 0.5f, v - 0.5f},
                                                {u + 0.5f, v + 0.5f},
                                                {u - 0.5f, v + 0.5f}};
        std::vector<cv::Point2f> inter;
        const double cover = cv::intersectConvexConvex(pixel, q, inter);
        // Skip the quad corners, where the white ring's corner cell ends.
        bool near_corner = false;
        for (const cv::Point2f& k : quad) {
          near_corner |= std::hypot(k.x - u, k.y - v) < cell_px;
        }
        if (near_corner) continue;
        const double expected =
            scene.tag_white_albedo -
            (scene.tag_white_albedo - scene.tag_black_albedo) * cover;
        const double err = std::abs(albedo(v, u) - expected) /
                           (scene.tag_white_albedo - scene.tag_black_albedo);
        max_err = std::max(max_err, err);
        sum_err += err;
        EXPECT_NEAR(mask(v, u), cover, 0.13);
        ++n;
      }
    }
    ASSERT_GT(n, 200);
    EXPECT_LT(max_err, 0.13);  // 8x8 supersampling
    EXPECT_LT(sum_err / n, 0.02);
  }
}

// With lens distortion: area and centroid of the rendered quad mask against
// the densely sampled distorted outline.
TEST(TagRenderer, DistortedQuadHasExactAreaAndCentroid) {
  const CameraModel camera = thesis_camera(true);
  const TagRenderer renderer(camera);
  EXPECT_LT(renderer.ray_residual_px(), 1e-4);
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    TagScene scene;
    scene.object_tag = random_tag(rng);
    scene.object_tag.tvec[0] *= 3;  // reach where distortion is strong
    scene.object_tag.tvec[1] *= 3;
    cv::Mat1f mask;
    renderer.render_albedo(scene, &mask);
    const double h = scene.object_tag.size_m / 2;
    std::vector<cv::Point3d> outline;
    constexpr int kSteps = 2000;
    const double xs[5] = {-h, h, h, -h, -h}, ys[5] = {-h, -h, h, h, -h};
    for (int e = 0; e < 4; ++e) {
      for (int k = 0; k < kSteps; ++k) {
        const double t = static_cast<double>(k) / kSteps;
        outline.emplace_back(xs[e] + t * (xs[e + 1] - xs[e]),
                             ys[e] + t * (ys[e + 1] - ys[e]), 0);
      }
    }
    std::vector<cv::Point2d> px;
    cv::projectPoints(outline, scene.object_tag.rvec, scene.object_tag.tvec,
                      camera.camera_matrix, camera.distortion, px);
    std::vector<cv::Point2f> poly(px.begin(), px.end());
    const cv::Moments mp = cv::moments(poly);
    const cv::Moments m = cv::moments(mask);
    EXPECT_NEAR(m.m00, std::abs(mp.m00), 1e-3 * std::abs(mp.m00));
    EXPECT_NEAR(m.m10 / m.m00, mp.m10 / mp.m00, 0.01);
    EXPECT_NEAR(m.m01 / m.m00, mp.m01 / mp.m00, 0.01);
  }
}

struct CornerStats {
  std::vector<double> errors;   // px, per corner
  cv::Point2d mean_raw_offset;  // libapriltag minus OpenCV truth
  int rendered = 0, detected = 0;
  std::vector<double> rot_err_deg, trans_err_mm;
};

CornerStats corner_stats(bool distorted, int poses, uint64_t seed) {
  const CameraModel camera = thesis_camera(distorted);
  const TagRenderer renderer(camera);
  const Detector detector("tag36h11", 1);
  std::mt19937_64 rng(seed);
  CornerStats stats;
  cv::Point2d offset_sum(0, 0);
  int offset_n = 0;
  for (int k = 0; k < poses; ++k) {
    TagScene scene;
    scene.object_tag = random_tag(rng);
    scene.texture_seed = k;
    const RenderedFrame frame =
        renderer.render(scene, thesis_photometry(rng), rng);
    if (!frame.tag_in_view) continue;
    ++stats.rendered;
    EXPECT_EQ(frame.occluded_fraction, 0.0);
    const auto dets =
        detector.detect(frame.image, &camera, scene.object_tag.size_m);
    const Detection* d = find_id(dets, scene.object_tag.id);
    if (d == nullptr) continue;
    ++stats.detected;
    for (int c = 0; c < 4; ++c) {
      const cv::Point2d raw = d->p[c] - frame.tag_corners_px[c];
      offset_sum += raw;
      ++offset_n;
      stats.errors.push_back(cv::norm(
          raw - cv::Point2d(kAprilTagPixelOffset, kAprilTagPixelOffset)));
    }
    if (!distorted) {
      cv::Matx33d r;
      cv::Rodrigues(scene.object_tag.rvec, r);
      stats.rot_err_deg.push_back(rotation_angle_deg(r, d->r));
      stats.trans_err_mm.push_back(cv::norm(d->t - scene.object_tag.tvec) *
                                   1000);
    }
  }
  stats.mean_raw_offset = offset_sum / std::max(offset_n, 1);
  return stats;
}

void check_corner_stats(const CornerStats& s, const char* what) {
  ASSERT_GT(s.rendered, 190);
  EXPECT_GE(s.detected, 0.95 * s.rendered) << what;
  ASSERT_FALSE(s.errors.empty());
  const double p50 = percentile(s.errors, 0.5);
  const double p95 = percentile(s.errors, 0.95);
  const double max = percentile(s.errors, 1.0);
  std::printf(
      "[%s] detected %d/%d, corner error p50 %.3f p95 %.3f max %.3f px, "
      "mean raw offset (%.3f, %.3f) px\n",
      what, s.detected, s.rendered, p50, p95, max, s.mean_raw_offset.x,
      s.mean_raw_offset.y);
  EXPECT_LT(p50, 0.25) << what;
  EXPECT_LT(p95, 0.5) << what;
  // libapriltag's corners sit half a pixel right/down of OpenCV's.
  EXPECT_NEAR(s.mean_raw_offset.x, kAprilTagPixelOffset, 0.1) << what;
  EXPECT_NEAR(s.mean_raw_offset.y, kAprilTagPixelOffset, 0.1) << what;
}

TEST(TagRenderer, AprilTagCornersMatchTruthWithoutDistortion) {
  const CornerStats s = corner_stats(false, 200, 21);
  check_corner_stats(s, "pinhole");
  // Pose from libapriltag recovers the truth frame: proves the corner order
  // and the tag-frame convention.
  ASSERT_FALSE(s.rot_err_deg.empty());
  std::printf(
      "[pinhole] pose error rotation p50 %.3f p95 %.3f deg, "
      "translation p50 %.3f p95 %.3f mm\n",
      percentile(s.rot_err_deg, 0.5), percentile(s.rot_err_deg, 0.95),
      percentile(s.trans_err_mm, 0.5), percentile(s.trans_err_mm, 0.95));
  EXPECT_LT(percentile(s.rot_err_deg, 0.5), 1.0);
  EXPECT_LT(percentile(s.rot_err_deg, 0.9), 1.5);
  EXPECT_LT(percentile(s.trans_err_mm, 0.5), 1.0);
  EXPECT_LT(percentile(s.trans_err_mm, 0.95), 1.5);
}

TEST(TagRenderer, AprilTagCornersMatchTruthWithDistortion) {
  check_corner_stats(corner_stats(true, 200, 22), "distorted");
}

// Exact truth pose, fronto-parallel-ish: the pose must be right to ~1 deg.
TEST(TagRenderer, AprilTagPoseGivesTruthFrame) {
  const CameraModel camera = thesis_camera(false);
  const TagRenderer renderer(camera);
  const Detector detector("tag36h11", 1);
  TagScene scene;
  scene.object_tag.id = 3;
  scene.object_tag.size_m = 0.04;
  scene.object_tag.rvec = {0.10, -0.12, 0.6};
  scene.object_tag.tvec = {0.01, -0.005, 0.24};
  std::mt19937_64 rng(5);
  Photometry ph;
  ph.blur_sigma_px = 0.6;
  ph.noise_sigma = 2;
  const RenderedFrame frame = renderer.render(scene, ph, rng);
  const auto dets = detector.detect(frame.image, &camera, 0.04);
  const Detection* d = find_id(dets, 3);
  ASSERT_NE(d, nullptr);
  cv::Matx33d r;
  cv::Rodrigues(scene.object_tag.rvec, r);
  EXPECT_LT(rotation_angle_deg(r, d->r), 1.0);
  EXPECT_LT(cv::norm(d->t - scene.object_tag.tvec), 1e-3);
  // det->p[0] is tag (-s/2, +s/2): left-bottom when the tag faces the camera.
  for (int c = 0; c < 4; ++c) {
    EXPECT_LT(cv::norm(d->p[c] - frame.tag_corners_px[c] -
                       cv::Point2d(kAprilTagPixelOffset, kAprilTagPixelOffset)),
              0.5);
  }
}

TEST(TagRenderer, OtherFamiliesDecodeWithTruthCorners) {
  const CameraModel camera = thesis_camera(true);
  const TagRenderer renderer(camera);
  for (const std::string family :
       {"tag16h5", "tag25h9", "tag36h10", "tagStandard41h12",
        "tagStandard52h13", "tagCircle21h7", "tagCustom48h12"}) {
    const Detector detector(family, 1);
    TagScene scene;
    scene.object_tag.family = family;
    scene.object_tag.id = 5;
    scene.object_tag.size_m = 0.03;
    scene.object_tag.rvec = {0.08, 0.05, 2.0};
    scene.object_tag.tvec = {0.005, 0.01, 0.23};
    std::mt19937_64 rng(9);
    Photometry ph;
    ph.blur_sigma_px = 0.6;
    ph.noise_sigma = 2;
    const RenderedFrame frame = renderer.render(scene, ph, rng);
    const auto dets = detector.detect(frame.image);
    const Detection* d = find_id(dets, 5);
    ASSERT_NE(d, nullptr) << family;
    for (int c = 0; c < 4; ++c) {
      EXPECT_LT(
          cv::norm(d->p[c] - frame.tag_corners_px[c] -
                   cv::Point2d(kAprilTagPixelOffset, kAprilTagPixelOffset)),
          0.5)
          << family << " corner " << c;
    }
  }
}

TEST(TagRenderer, DistractorIsFoundAndDoesNotDisturbObjectTag) {
  const CameraModel camera = thesis_camera(true);
  const TagRenderer renderer(camera);
  const Detector detector("tag36h11", 2);
  TagScene scene;
  scene.object_tag.id = 7;
  scene.object_tag.rvec = {0.05, -0.04, 0.3};
  scene.object_tag.tvec = {-0.02, 0.0, 0.24};
  TagPlacement distractor;
  distractor.id = 12;
  distractor.size_m = 0.03;
  distractor.rvec = {-0.1, 0.15, -0.4};
  distractor.tvec = {0.095, 0.03, 0.27};
  Photometry ph;
  ph.blur_sigma_px = 0.6;
  ph.noise_sigma = 2;

  std::mt19937_64 rng_a(3), rng_b(3);
  const RenderedFrame alone = renderer.render(scene, ph, rng_a);
  TagScene with = scene;
  with.distractors.push_back(distractor);
  const RenderedFrame both = renderer.render(with, ph, rng_b);
  EXPECT_GT(cv::norm(alone.image, both.image, cv::NORM_L1), 1e5);

  const auto dets_alone = detector.detect(alone.image);
  const auto dets_both = detector.detect(both.image);
  EXPECT_EQ(dets_alone.size(), 1u);
  ASSERT_EQ(dets_both.size(), 2u);
  const Detection* obj_a = find_id(dets_alone, 7);
  const Detection* obj_b = find_id(dets_both, 7);
  const Detection* dis = find_id(dets_both, 12);
  ASSERT_NE(obj_a, nullptr);
  ASSERT_NE(obj_b, nullptr);
  ASSERT_NE(dis, nullptr);
  const auto dis_truth = project_tag_corners(camera, distractor);
  const cv::Point2d off(kAprilTagPixelOffset, kAprilTagPixelOffset);
  for (int c = 0; c < 4; ++c) {
    EXPECT_LT(cv::norm(obj_b->p[c] - obj_a->p[c]), 1e-6);
    EXPECT_LT(cv::norm(obj_b->p[c] - both.tag_corners_px[c] - off), 0.5);
    EXPECT_LT(cv::norm(dis->p[c] - dis_truth[c] - off), 0.5);
  }
}

TEST(TagRenderer, OccludersReportCoveredTagArea) {
  const CameraModel camera = thesis_camera(false);
  const TagRenderer renderer(camera);
  const Detector detector("tag36h11", 2);
  TagScene scene;
  scene.object_tag.id = 7;
  scene.object_tag.tvec = {0.0, 0.0, 0.24};  // quad: 100 px square
  Photometry ph;
  ph.noise_sigma = 2;
  ph.blur_sigma_px = 0.6;
  std::mt19937_64 rng(1);

  const RenderedFrame clear = renderer.render(scene, ph, rng);
  EXPECT_EQ(clear.occluded_fraction, 0.0);
  EXPECT_TRUE(clear.tag_in_view);

  // A finger far from the tag: still 0.
  TagScene away = scene;
  away.capsules.push_back({{20, 20}, {120, 60}, 15, 0.55});
  const RenderedFrame far_frame = renderer.render(away, ph, rng);
  EXPECT_EQ(far_frame.occluded_fraction, 0.0);
  EXPECT_GT(cv::norm(far_frame.image, clear.image, cv::NORM_L1), 1e4);

  // A vertical finger over the left part of the tag: the quad spans
  // u in [322.3-50, 322.3+50]; a capsule of radius 10 centred at u = 282.3
  // covers 20 px of its 100 px width (plus the antialiased rims).
  const auto c = clear.tag_corners_px;
  const double left = c[0].x, right = c[1].x;
  ASSERT_NEAR(right - left, 100, 0.5);
  TagScene part = scene;
  part.capsules.push_back({{left + 20, 100}, {left + 20, 400}, 10, 0.6});
  const RenderedFrame occluded = renderer.render(part, ph, rng);
  EXPECT_NEAR(occluded.occluded_fraction, 0.20, 0.01);

  // An ellipse over everything: fully occluded and not detectable.
  TagScene full = scene;
  full.ellipses.push_back({{322.3, 237.8}, {120, 90}, 20, 0.5});
  const RenderedFrame hidden = renderer.render(full, ph, rng);
  EXPECT_NEAR(hidden.occluded_fraction, 1.0, 1e-6);
  EXPECT_EQ(find_id(detector.detect(hidden.image), 7), nullptr);
  EXPECT_NE(find_id(detector.detect(clear.image), 7), nullptr);
}

TEST(TagRenderer, DeterministicGivenSeedAndThreadCount) {
  const CameraModel camera = thesis_camera(true);
  const TagRenderer renderer(camera);
  std::mt19937_64 pose_rng(4);
  TagScene scene;
  scene.object_tag = random_tag(pose_rng);
  scene.distractors.push_back(random_tag(pose_rng, 9));
  scene.distractors.back().tvec += cv::Vec3d(0.08, 0, 0.02);
  scene.capsules.push_back({{100, 300}, {250, 420}, 25, 0.6});
  Photometry ph;
  ph.noise_sigma = 2;
  ph.blur_sigma_px = 0.6;
  ph.motion_blur_px = {1.5, -0.5};

  std::mt19937_64 a(42), b(42), c(43);
  const RenderedFrame fa = renderer.render(scene, ph, a);
  const RenderedFrame fb = renderer.render(scene, ph, b);
  const RenderedFrame fc = renderer.render(scene, ph, c);
  EXPECT_EQ(cv::norm(fa.image, fb.image, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(fa.image != fc.image), 100000);
  // The noise has the requested sigma: the difference of two independent
  // noise draws has sigma * sqrt(2) (minus quantisation and clipping).
  cv::Mat diff;
  cv::subtract(fa.image, fc.image, diff, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff, mean, stddev);
  EXPECT_NEAR(stddev[0], 2 * std::sqrt(2.0), 0.15);
  EXPECT_NEAR(mean[0], 0, 0.05);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    std::mt19937_64 d(42);
    const RenderedFrame fd = renderer.render(scene, ph, d);
    EXPECT_EQ(cv::norm(fa.image, fd.image, cv::NORM_INF), 0.0);
  }
  // Without noise the seed does not matter.
  ph.noise_sigma = 0;
  std::mt19937_64 e(1), f(2);
  EXPECT_EQ(cv::norm(renderer.render(scene, ph, e).image,
                     renderer.render(scene, ph, f).image, cv::NORM_INF),
            0.0);
}

TEST(TagRenderer, PhotometryScalesGreyLevels) {
  const CameraModel camera = thesis_camera(false);
  const TagRenderer renderer(camera);
  TagScene scene;
  scene.object_tag.tvec = {0, 0, 0.24};
  scene.face.texture_amplitude = 0;
  Photometry ph;
  std::mt19937_64 rng(1);
  const cv::Mat1b base = renderer.render(scene, ph, rng).image;
  // A pixel on the face (left of the tag) and one on the background.
  const cv::Point face(322 - 120, 238), background(5, 5);
  EXPECT_NEAR(base(face), 255 * 0.85, 0.51);
  EXPECT_NEAR(base(background), 255 * 0.27, 0.27 * 255 * 0.16);
  ph.gain = 0.5;
  ph.gradient = {0.4, 0};
  const cv::Mat1b dim = renderer.render(scene, ph, rng).image;
  const double light = 0.5 * (1 + 0.4 * (face.x - 322.3) / 640);
  EXPECT_NEAR(dim(face), 255 * 0.85 * light, 0.51);
  EXPECT_THROW(TagRenderer(CameraModel{}), std::invalid_argument);
}

}  // namespace
}  // namespace pushlab
