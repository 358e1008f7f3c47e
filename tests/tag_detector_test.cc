// lib/track/tag_detector on tags drawn here with OpenCV from lib/tag's cell
// grid (area-sampled through a known homography), so the true corners are
// known exactly and nothing of lib/synth or lib/track draws them.
#include "pushlab/track/tag_detector.h"

#include <gtest/gtest.h>

#include <array>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "pushlab/tag/tag_code.h"

namespace pushlab {
namespace {

constexpr int kWidth = 320, kHeight = 240;
constexpr int kSamples = 6;  // per pixel and axis
constexpr uint8_t kBlack = 20, kWhite = 230, kBackground = 120;

// The grid's cell coordinates (x = column, y = row, one unit a cell) to
// image points, OpenCV convention (integer = pixel centre).
struct DrawnTag {
  cv::Mat1b image;
  std::array<cv::Point2d, 4> corners;  // det->p order
};

cv::Point2d apply(const cv::Matx33d& h, double x, double y) {
  const cv::Vec3d p = h * cv::Vec3d(x, y, 1);
  return {p[0] / p[2], p[1] / p[2]};
}

// Draws the tag whose grid corners (0,0), (n,0), (n,n), (0,n) land on the
// image points `grid_corners`, on a uniform background.
DrawnTag draw_tag(const std::string& family, int id,
                  const std::vector<cv::Point2f>& grid_corners) {
  const TagCode code = tag_code(TagFamily(family), id);
  const int n = code.total_width;
  const std::vector<cv::Point2f> grid = {
      {0, 0}, {float(n), 0}, {float(n), float(n)}, {0, float(n)}};
  const cv::Matx33d h = cv::getPerspectiveTransform(grid, grid_corners);
  const cv::Matx33d inv = h.inv();
  DrawnTag out;
  out.image = cv::Mat1b(kHeight, kWidth);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      double sum = 0;
      for (int sy = 0; sy < kSamples; ++sy) {
        for (int sx = 0; sx < kSamples; ++sx) {
          // Pixel (u, v) covers [u - 0.5, u + 0.5] x [v - 0.5, v + 0.5].
          const cv::Point2d c = apply(inv, u - 0.5 + (sx + 0.5) / kSamples,
                                      v - 0.5 + (sy + 0.5) / kSamples);
          double value = kBackground;
          if (c.x >= 0 && c.y >= 0 && c.x < n && c.y < n) {
            const TagCell cell =
                code.at(static_cast<int>(c.y), static_cast<int>(c.x));
            if (cell != TagCell::kUndefined) {
              value = cell == TagCell::kWhite ? kWhite : kBlack;
            }
          }
          sum += value;
        }
      }
      out.image(v, u) = cv::saturate_cast<uint8_t>(sum / (kSamples * kSamples));
    }
  }
  // The detected quad is the centred width_at_border cells; det->p order is
  // tag frame (-,+), (+,+), (+,-), (-,-) with tag x = column, y = row.
  const double b0 = (n - code.width_at_border) / 2.0;
  const double b1 = b0 + code.width_at_border;
  out.corners = {apply(h, b0, b1), apply(h, b1, b1), apply(h, b1, b0),
                 apply(h, b0, b0)};
  return out;
}

const TagDetection* find_id(const std::vector<TagDetection>& dets, int id) {
  for (const TagDetection& d : dets) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

// libapriltag's corners come out up to ~0.2 px off the drawn ones (a shift
// of the whole quad up-left); a pixel-centre convention error would be 0.5.
constexpr double kCornerTolerance = 0.25;

void expect_corners(const TagDetection& d, const DrawnTag& tag,
                    double tol = kCornerTolerance) {
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(d.corners[c].x, tag.corners[c].x, tol) << "corner " << c;
    EXPECT_NEAR(d.corners[c].y, tag.corners[c].y, tol) << "corner " << c;
  }
}

TEST(TagDetector, FindsUprightTagAtItsCorners) {
  // 12 px cells; grid from (60.5, 40.5): corners off the pixel grid.
  const DrawnTag tag = draw_tag(
      "tag36h11", 0,
      {{60.5f, 40.5f}, {180.5f, 40.5f}, {180.5f, 160.5f}, {60.5f, 160.5f}});
  // Quad from 60.5 + 12 = 72.5 to 168.5 in x, 52.5 to 148.5 in y: corner 0
  // is bottom-left.
  ASSERT_NEAR(tag.corners[0].x, 72.5, 1e-9);
  ASSERT_NEAR(tag.corners[0].y, 148.5, 1e-9);
  const TagDetector detector("tag36h11");
  const std::vector<TagDetection> dets = detector.detect(tag.image);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].id, 0);
  EXPECT_EQ(dets[0].hamming, 0);
  EXPECT_GT(dets[0].margin, 50);
  expect_corners(dets[0], tag);
}

TEST(TagDetector, FindsTagUnderPerspectiveAtItsCorners) {
  const DrawnTag tag = draw_tag(
      "tag36h11", 42,
      {{95.3f, 30.8f}, {230.1f, 55.6f}, {215.7f, 200.2f}, {70.4f, 170.9f}});
  const TagDetector detector("tag36h11");
  const std::vector<TagDetection> dets = detector.detect(tag.image);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].id, 42);
  EXPECT_EQ(dets[0].hamming, 0);
  expect_corners(dets[0], tag);
}

TEST(TagDetector, RoiGivesFullImageCorners) {
  const DrawnTag tag = draw_tag(
      "tag36h11", 7,
      {{150.2f, 90.7f}, {250.2f, 90.7f}, {250.2f, 190.7f}, {150.2f, 190.7f}});
  const TagDetector detector("tag36h11");
  const std::vector<TagDetection> dets =
      detector.detect(tag.image, cv::Rect(140, 80, 120, 120));
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].id, 7);
  expect_corners(dets[0], tag);
  // A region away from the tag finds nothing.
  EXPECT_TRUE(detector.detect(tag.image, cv::Rect(0, 0, 100, 80)).empty());
}

TEST(TagDetector, AlignedRoiSnapsOriginDown) {
  const cv::Size image(640, 480);
  EXPECT_EQ(TagDetector::aligned_roi(cv::Rect(100, 50, 60, 60), image),
            cv::Rect(96, 48, 64, 62));
  EXPECT_EQ(TagDetector::aligned_roi(cv::Rect(), image),
            cv::Rect(0, 0, 640, 480));
  EXPECT_EQ(TagDetector::aligned_roi(cv::Rect(600, 470, 100, 100), image),
            cv::Rect(576, 432, 64, 48));
  EXPECT_EQ(TagDetector::aligned_roi(cv::Rect(700, 10, 10, 10), image),
            cv::Rect());
}

TEST(TagDetector, OtherIdsFamiliesAndEmptyImagesAreNotDetected) {
  const std::vector<cv::Point2f> where = {
      {80.5f, 40.5f}, {200.5f, 40.5f}, {200.5f, 160.5f}, {80.5f, 160.5f}};
  const TagDetector detector("tag36h11");
  const std::vector<TagDetection> dets =
      detector.detect(draw_tag("tag36h11", 5, where).image);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].id, 5);
  EXPECT_EQ(find_id(dets, 0), nullptr);
  // A tag of another family is no tag36h11 tag.
  EXPECT_TRUE(detector.detect(draw_tag("tag25h9", 5, where).image).empty());
  // Nor is a blank image, or none.
  EXPECT_TRUE(detector.detect(cv::Mat1b(kHeight, kWidth, uint8_t{kBackground}))
                  .empty());
  EXPECT_TRUE(detector.detect(cv::Mat1b()).empty());
  EXPECT_EQ(detector.family().name(), "tag36h11");
}

TEST(TagDetector, UnknownFamilyThrows) {
  EXPECT_THROW(TagDetector("tag36h12"), std::invalid_argument);
}

}  // namespace
}  // namespace pushlab
