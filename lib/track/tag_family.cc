#include "pushlab/track/tag_family.h"

#include "pushlab/tag/tag_code.h"

namespace pushlab {

TagTemplate make_tag_template(const TagFamily& family, int id) {
  const TagCode code = tag_code(family, id);
  TagTemplate tmpl;
  tmpl.total_width = code.total_width;
  tmpl.width_at_border = code.width_at_border;
  tmpl.border_start = (code.total_width - code.width_at_border) / 2;
  tmpl.reversed_border = code.reversed_border;
  const int n = tmpl.total_width;
  tmpl.cells = cv::Mat1s(n, n);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      tmpl.cells(y, x) = static_cast<int16_t>(code.at(y, x));
    }
  }
  return tmpl;
}

}  // namespace pushlab
