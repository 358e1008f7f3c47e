#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "pushlab/tag/tag_family.h"

struct apriltag_detector;

namespace pushlab {

struct TagDetection {
  int id = 0;
  int hamming = 0;
  double margin = 0;  // libapriltag decision margin
  // Corners in full-image pixels, OpenCV convention (integer = pixel
  // centre, i.e. libapriltag's +0.5 already removed), det->p order: tag
  // frame (-s/2,+s/2), (+s/2,+s/2), (+s/2,-s/2), (-s/2,-s/2).
  std::array<cv::Point2d, 4> corners;
};

struct TagDetectorOptions {
  double quad_decimate = 2.0;  // corners are refined at full resolution
  int max_hamming = 1;         // fewer false ids than libapriltag's 2
  // Least grey-level range of a pixel's neighbourhood for it to be
  // thresholded. libapriltag's 5 turns the sensor noise in uniform cells
  // (a range of 10-15 levels over a neighbourhood) into speckle that a
  // third of the detection time went to; a tag's edges span ~100 levels.
  int min_white_black_diff = 15;
};

// libapriltag detector for one family. Not thread-safe: one per thread.
class TagDetector {
 public:
  TagDetector(const std::string& family,
              const TagDetectorOptions& options = {});
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // Every tag of the family in `roi` of the grey image (full image if
  // empty); corners are in full-image coordinates. The ROI origin is
  // snapped down to a multiple of kRoiAlign so that libapriltag's
  // threshold tiles fall where they fall in the full frame.
  // quad_decimate > 0 overrides the options' for this call.
  std::vector<TagDetection> detect(const cv::Mat1b& image, cv::Rect roi = {},
                                   double quad_decimate = 0) const;

  const TagFamily& family() const { return *family_; }

  // A multiple of libapriltag's threshold tile (4 decimated pixels) for
  // decimation 2, 3 and 4.
  static constexpr int kRoiAlign = 48;
  // The aligned, clipped rectangle detect() actually looks at.
  static cv::Rect aligned_roi(cv::Rect roi, cv::Size image);

 private:
  std::unique_ptr<TagFamily> family_;
  apriltag_detector* detector_ = nullptr;
  double quad_decimate_ = 2;
};

}  // namespace pushlab
