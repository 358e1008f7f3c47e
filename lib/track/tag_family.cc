#include "pushlab/track/tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <cstdlib>
#include <stdexcept>

namespace pushlab {
namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr FamilyEntry kFamilies[] = {
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

const FamilyEntry& find_family(const std::string& name) {
  for (const FamilyEntry& entry : kFamilies) {
    if (name == entry.name) return entry;
  }
  std::string known;
  for (const FamilyEntry& entry : kFamilies) {
    known += known.empty() ? "" : ", ";
    known += entry.name;
  }
  throw std::invalid_argument("unknown AprilTag family '" + name +
                              "' (libapriltag knows: " + known + ")");
}

}  // namespace

TagFamily::TagFamily(const std::string& name) : name_(name) {
  const FamilyEntry& entry = find_family(name);
  family_ = entry.create();
  destroy_ = entry.destroy;
  if (family_ == nullptr) {
    throw std::runtime_error("libapriltag could not create family " + name);
  }
}

TagFamily::~TagFamily() {
  if (family_ != nullptr) destroy_(family_);
}

int TagFamily::code_count() const { return static_cast<int>(family_->ncodes); }

std::vector<std::string> tag_family_names() {
  std::vector<std::string> names;
  for (const FamilyEntry& entry : kFamilies) names.emplace_back(entry.name);
  return names;
}

TagTemplate make_tag_template(const TagFamily& family, int id) {
  apriltag_family_t* f = family.get();
  if (id < 0 || id >= static_cast<int>(f->ncodes)) {
    throw std::invalid_argument("tag id " + std::to_string(id) +
                                " out of range for " + family.name() + " (0.." +
                                std::to_string(f->ncodes - 1) + ")");
  }
  TagTemplate tmpl;
  tmpl.total_width = f->total_width;
  tmpl.width_at_border = f->width_at_border;
  tmpl.border_start = (f->total_width - f->width_at_border) / 2;
  tmpl.reversed_border = f->reversed_border;
  const int n = tmpl.total_width;

  // libapriltag's own drawing: bit order and orientation are by construction
  // those the detector decodes. Debian's build does not export
  // image_u8_destroy; the image is two calloc'd blocks.
  image_u8_t* im = apriltag_to_image(f, id);
  if (im == nullptr) throw std::runtime_error("apriltag_to_image failed");
  cv::Mat1b drawn(n, n);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) drawn(y, x) = im->buf[y * im->stride + x];
  }
  std::free(im->buf);
  std::free(im);

  // apriltag_to_image leaves undefined cells black: only the data bits and
  // the two rings of the quad edge are known (classic: the black ring is the
  // quad's outer ring, the white one just outside; reversed: the other way
  // round). The rest (the circle families' corners) is transparent.
  cv::Mat1b defined(n, n, uint8_t{0});
  const int b = tmpl.border_start;
  for (uint32_t i = 0; i < f->nbits; ++i) {
    // bit_x/bit_y are signed offsets from the quad start stored as uint32.
    const int x = b + static_cast<int32_t>(f->bit_x[i]);
    const int y = b + static_cast<int32_t>(f->bit_y[i]);
    if (x >= 0 && x < n && y >= 0 && y < n) defined(y, x) = 1;
  }
  auto mark_ring = [&](int start, int width) {
    if (start < 0 || width <= 0 || start + width > n) return;
    for (int i = 0; i < width; ++i) {
      defined(start, start + i) = 1;
      defined(start + width - 1, start + i) = 1;
      defined(start + i, start) = 1;
      defined(start + i, start + width - 1) = 1;
    }
  };
  mark_ring(b, tmpl.width_at_border);
  mark_ring(b - 1, tmpl.width_at_border + 2);
  tmpl.cells = cv::Mat1s(n, n, int16_t{-1});
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      if (defined(y, x)) tmpl.cells(y, x) = drawn(y, x) ? 1 : 0;
    }
  }
  return tmpl;
}

}  // namespace pushlab
