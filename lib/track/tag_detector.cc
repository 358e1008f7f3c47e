#include "pushlab/track/tag_detector.h"

#include <apriltag/apriltag.h>

#include <stdexcept>

namespace pushlab {

TagDetector::TagDetector(const std::string& family,
                         const TagDetectorOptions& options)
    : family_(std::make_unique<TagFamily>(family)) {
  detector_ = apriltag_detector_create();
  if (detector_ == nullptr) {
    throw std::runtime_error("apriltag_detector_create failed");
  }
  apriltag_detector_add_family_bits(detector_, family_->get(),
                                    options.max_hamming);
  quad_decimate_ = options.quad_decimate;
  detector_->quad_sigma = 0;
  detector_->refine_edges = 1;
  detector_->decode_sharpening = 0.25;
  detector_->qtp.min_white_black_diff = options.min_white_black_diff;
  detector_->nthreads = 1;  // parallelism is over frames, not inside one
}

TagDetector::~TagDetector() {
  // Destroys the detector's own family table, not the family itself.
  if (detector_ != nullptr) apriltag_detector_destroy(detector_);
}

cv::Rect TagDetector::aligned_roi(cv::Rect roi, cv::Size image) {
  const cv::Rect full(0, 0, image.width, image.height);
  if (roi.area() <= 0) return full;
  roi &= full;
  if (roi.area() <= 0) return {};
  const int x0 = roi.x / kRoiAlign * kRoiAlign;
  const int y0 = roi.y / kRoiAlign * kRoiAlign;
  cv::Rect aligned(x0, y0, roi.x + roi.width - x0, roi.y + roi.height - y0);
  return aligned & full;
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat1b& image,
                                              cv::Rect roi,
                                              double quad_decimate) const {
  std::vector<TagDetection> out;
  if (image.empty()) return out;
  const cv::Rect r = aligned_roi(roi, image.size());
  if (r.width < 8 || r.height < 8) return out;
  cv::Mat1b crop = image(r);
  // libapriltag reads with a stride; a sub-matrix keeps the parent's.
  image_u8_t im{crop.cols, crop.rows, static_cast<int>(crop.step[0]),
                crop.data};
  detector_->quad_decimate =
      static_cast<float>(quad_decimate > 0 ? quad_decimate : quad_decimate_);
  zarray_t* detections = apriltag_detector_detect(detector_, &im);
  if (detections == nullptr) return out;
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    TagDetection d;
    d.id = det->id;
    d.hamming = det->hamming;
    d.margin = det->decision_margin;
    for (int c = 0; c < 4; ++c) {
      // libapriltag puts pixel centres at +0.5; OpenCV at integers.
      d.corners[c] =
          cv::Point2d(det->p[c][0] - 0.5 + r.x, det->p[c][1] - 0.5 + r.y);
    }
    out.push_back(d);
  }
  apriltag_detections_destroy(detections);
  return out;
}

}  // namespace pushlab
