#include "pushlab/io/frame_numbering.h"

#include <fmt/format.h>

#include <cmath>

namespace pushlab {

long FrameNumbering::next(std::optional<double> seconds) {
  long n = last_ + 1;
  if (seconds && rate_ > 0 && std::isfinite(*seconds)) {
    const double exact = *seconds * rate_;
    const long nearest = std::lround(exact);
    if (nearest > last_) {
      if (std::abs(exact - static_cast<double>(nearest)) >= 0.25) ++off_grid_;
      n = nearest;
    } else {
      ++untimed_;
    }
  } else {
    ++untimed_;
  }
  if (n > last_ + 1) add_gap(last_ + 1, n - last_ - 1);
  last_ = n;
  return n;
}

void FrameNumbering::add_gap(long first, long count) {
  if (!gaps_.empty() && gaps_.back().first + gaps_.back().count == first) {
    gaps_.back().count += count;  // consecutive unreadable images: one gap
  } else {
    gaps_.push_back({first, count});
  }
}

long FrameNumbering::lost() const {
  long n = 0;
  for (const FrameGap& g : gaps_) n += g.count;
  return n;
}

std::vector<std::string> numbering_warnings(
    const std::string& what, const FrameNumbering& numbering,
    const std::function<double(long)>& time_of) {
  std::vector<std::string> out;
  constexpr size_t kListed = 10;
  const auto& gaps = numbering.gaps();
  for (size_t k = 0; k < gaps.size() && k < kListed; ++k) {
    const FrameGap& g = gaps[k];
    const long last = g.first + g.count - 1;
    out.push_back(
        g.count == 1
            ? fmt::format("{}: frame {} (t {:.3f} s) lost: 1 frame missing "
                          "or not decodable; later frames keep their times",
                          what, g.first, time_of(g.first))
            : fmt::format("{}: frames {}-{} (t {:.3f}-{:.3f} s) lost: {} "
                          "frames missing or not decodable; later frames "
                          "keep their times",
                          what, g.first, last, time_of(g.first), time_of(last),
                          g.count));
  }
  if (gaps.size() > kListed) {
    long rest = 0;
    for (size_t k = kListed; k < gaps.size(); ++k) rest += gaps[k].count;
    out.push_back(
        fmt::format("{}: {} more gaps lose {} more frames ({} in all)", what,
                    gaps.size() - kListed, rest, numbering.lost()));
  }
  if (numbering.untimed() > 0) {
    out.push_back(fmt::format(
        "{}: {} frames have no container timestamp{}: numbered as decoded, "
        "which assumes no frame was lost before them",
        what, numbering.untimed(),
        numbering.rate() > 0 ? " after the previous frame's"
                             : " (no frame rate announced)"));
  }
  if (numbering.off_grid() > 0) {
    out.push_back(fmt::format(
        "{}: {} frames' timestamps lie off the {:g} fps frame grid (variable "
        "frame rate?): numbered by the nearest grid frame; give "
        "video.timestamps for their exact times",
        what, numbering.off_grid(), numbering.rate()));
  }
  return out;
}

}  // namespace pushlab
