#include "synth/tag_pattern.h"

namespace pushlab {

TagPattern make_tag_pattern(const std::string& family, int id) {
  const TagFamily f(family);
  const TagTemplate tmpl = make_tag_template(f, id);
  TagPattern pattern;
  pattern.family = family;
  pattern.id = id;
  pattern.total_width = tmpl.total_width;
  pattern.width_at_border = tmpl.width_at_border;
  pattern.border_start = tmpl.border_start;
  pattern.reversed_border = tmpl.reversed_border;
  const int n = tmpl.total_width;
  pattern.cells = cv::Mat1b(n, n, TagPattern::kUndefined);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const int16_t cell = tmpl.cells(y, x);
      if (cell >= 0) {
        pattern.cells(y, x) =
            cell > 0 ? TagPattern::kWhite : TagPattern::kBlack;
      }
    }
  }
  return pattern;
}

}  // namespace pushlab
