#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

// libapriltag's family type, opaque here so that users need not include
// apriltag.h.
struct apriltag_family;

namespace pushlab {

// Owns one libapriltag family instance (tag36h11_create() ...). Not
// copyable: libapriltag keeps decoder state in it.
class TagFamily {
 public:
  // Throws std::invalid_argument naming the known families.
  explicit TagFamily(const std::string& name);
  ~TagFamily();
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;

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

// The known image of one tag in its own frame, for photometric alignment.
// cells(row, col): 0 black, 1 white, -1 undefined (circle family corners);
// row = tag-frame y, col = tag-frame x (libapriltag's apriltag_to_image). The
// detected quad (edge = tag size) spans cells [border_start, border_start +
// width_at_border) on both axes: for tag36h11 the 8x8 black square inside
// the 10x10 image whose outer ring is white. The renderer of synth paints
// this same template.
struct TagTemplate {
  int total_width = 0;
  int width_at_border = 0;
  int border_start = 0;
  bool reversed_border = false;  // white inside the black/white quad edge
  cv::Mat1s cells;

  // Cell edge in metres for a detected quad of edge size_m.
  double cell_size(double size_m) const { return size_m / width_at_border; }
  // Tag-frame coordinate (metres, origin at the tag centre) of cell border k.
  double border_coordinate(int k, double size_m) const {
    return (k - 0.5 * total_width) * cell_size(size_m);
  }
};

// Throws std::invalid_argument for an id out of range.
TagTemplate make_tag_template(const TagFamily& family, int id);

}  // namespace pushlab
