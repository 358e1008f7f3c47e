#pragma once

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

}  // namespace pushlab
