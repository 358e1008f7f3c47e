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
      {"group", "--group"},
  };
  const auto it = kOptions.find(field);
  return it == kOptions.end() ? field : it->second;
}

}  // namespace pushlab
