#include "pushlab/tag/tag_code.h"

#include <apriltag/apriltag.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pushlab {

TagCode tag_code(const TagFamily& family, int id) {
  apriltag_family_t* f = family.get();
  if (id < 0 || id >= static_cast<int>(f->ncodes)) {
    throw std::invalid_argument("tag id " + std::to_string(id) +
                                " out of range for " + family.name() + " (0.." +
                                std::to_string(f->ncodes - 1) + ")");
  }
  TagCode code;
  code.total_width = f->total_width;
  code.width_at_border = f->width_at_border;
  code.reversed_border = f->reversed_border;
  const int n = code.total_width;
  const int b = (n - code.width_at_border) / 2;  // first cell of the quad

  // libapriltag's own drawing: bit order and orientation are by construction
  // those the detector decodes. Debian's build does not export
  // image_u8_destroy; the image is two calloc'd blocks.
  image_u8_t* im = apriltag_to_image(f, id);
  if (im == nullptr) throw std::runtime_error("apriltag_to_image failed");
  std::vector<uint8_t> drawn(static_cast<size_t>(n) * n);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) drawn[y * n + x] = im->buf[y * im->stride + x];
  }
  std::free(im->buf);
  std::free(im);

  // apriltag_to_image leaves undefined cells black: only the data bits and
  // the two rings of the quad edge are known (classic: the black ring is the
  // quad's outer ring, the white one just outside; reversed: the other way
  // round). The rest (the circle families' corners) is transparent.
  std::vector<uint8_t> defined(static_cast<size_t>(n) * n, 0);
  for (uint32_t i = 0; i < f->nbits; ++i) {
    // bit_x/bit_y are signed offsets from the quad start stored as uint32.
    const int x = b + static_cast<int32_t>(f->bit_x[i]);
    const int y = b + static_cast<int32_t>(f->bit_y[i]);
    if (x >= 0 && x < n && y >= 0 && y < n) defined[y * n + x] = 1;
  }
  auto mark_ring = [&](int start, int width) {
    if (start < 0 || width <= 0 || start + width > n) return;
    for (int i = 0; i < width; ++i) {
      defined[start * n + start + i] = 1;
      defined[(start + width - 1) * n + start + i] = 1;
      defined[(start + i) * n + start] = 1;
      defined[(start + i) * n + start + width - 1] = 1;
    }
  };
  mark_ring(b, code.width_at_border);
  mark_ring(b - 1, code.width_at_border + 2);
  code.cells.assign(static_cast<size_t>(n) * n, TagCell::kUndefined);
  for (size_t k = 0; k < code.cells.size(); ++k) {
    if (defined[k])
      code.cells[k] = drawn[k] ? TagCell::kWhite : TagCell::kBlack;
  }
  return code;
}

}  // namespace pushlab
