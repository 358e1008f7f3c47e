#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

// libapriltag's family type, kept opaque so users of this header need not
// include apriltag.h.
struct apriltag_family;

namespace pushlab {

// Owns one libapriltag family instance (tag36h11_create() ...), e.g. to add to
// a detector. Not copyable: libapriltag keeps decoder state in it.
class AprilTagFamily {
 public:
  // Throws std::invalid_argument for a family libapriltag does not have.
  explicit AprilTagFamily(const std::string& name);
  ~AprilTagFamily();
  AprilTagFamily(const AprilTagFamily&) = delete;
  AprilTagFamily& operator=(const AprilTagFamily&) = delete;

  apriltag_family* get() const { return family_; }
  const std::string& name() const { return name_; }
  int code_count() const;

 private:
  std::string name_;
  apriltag_family* family_ = nullptr;
  void (*destroy_)(apriltag_family*) = nullptr;
};

// Every family name libapriltag 3.3 knows.
std::vector<std::string> tag_family_names();

// The bit image of one tag, exactly as libapriltag's apriltag_to_image draws
// it (row index = tag-frame y, column index = tag-frame x), plus which cells
// are undefined (the corners of the circle families: show what is behind).
//
// Geometry: the quad libapriltag detects (and whose edge is the tag size of
// estimate_tag_pose, i.e. `size_m` in session.yaml) spans `width_at_border`
// cells starting at cell `border_start` in both axes; for tag36h11 that is
// the 8x8 black square inside the 10x10 image whose outer ring is white.
struct TagPattern {
  static constexpr uint8_t kBlack = 0;
  static constexpr uint8_t kWhite = 255;
  static constexpr uint8_t kUndefined = 128;

  std::string family;
  int id = 0;
  int total_width = 0;           // cells per side of the whole image
  int width_at_border = 0;       // cells per side of the detected quad
  int border_start = 0;          // first cell of the detected quad
  bool reversed_border = false;  // white inside the black/white quad edge
  cv::Mat1b cells;  // total_width x total_width: kBlack, kWhite, kUndefined

  // Edge of one cell for a tag whose detected quad has edge `size_m`.
  double cell_size(double size_m) const { return size_m / width_at_border; }
};

// Throws std::invalid_argument for an unknown family or an id out of range.
TagPattern make_tag_pattern(const std::string& family, int id);

}  // namespace pushlab
