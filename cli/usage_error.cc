#include "usage_error.h"

#include <map>

namespace pushlab {

std::string option_for_field(const std::string& field) {
  // RewardSettings (reward-map, fit, batch) and SynthOptions (synth).
  static const std::map<std::string, std::string> kOptions = {
      {"manipulation", "--manipulation"},
      {"pk_ref", "--pk-ref"},
      {"pk_weights", "--pk-weights"},
      {"axis", "--axis"},
      {"w_h", "--wh"},
      {"w_v", "--wv"},
      {"resolution", "--resolution"},
      {"fps", "--fps"},
      {"duration_scale", "--duration-scale"},
      {"noise", "--noise"},
      {"occlusion", "--occlusion"},
      {"variation", "--variation"},
      {"tag_id", "--tag-id"},
      {"bundle", "--bundle"},
      {"bundle_cover_s", "--bundle-cover"},
      {"group", "--group"},
      {"format", "--format"},
      {"start_time_s", "--start-time"},
      {"bag_image", "--bag-image"},
      {"bag_compression", "--bag-compression"},
      {"biotac_layout", "--biotac-layout"},
      {"bag_pushes", "--bag-pushes"},
      {"video", "--video"},
      {"camera_form", "--camera-form"},
      {"biotac_form", "--biotac-form"},
  };
  const auto it = kOptions.find(field);
  return it == kOptions.end() ? field : it->second;
}

}  // namespace pushlab
