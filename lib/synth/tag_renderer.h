#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "pushlab/io/camera_model.h"

namespace pushlab {

// A tag placed in the scene. Tag frame = libapriltag's: origin at the tag
// centre, x right and y down in the image when the tag faces the camera, z
// away from the camera (into the object).
struct TagPlacement {
  std::string family = "tag36h11";
  int id = 0;
  double size_m = 0.04;     // edge of the detected quad (black border)
  cv::Vec3d rvec{0, 0, 0};  // tag frame -> camera frame (Rodrigues)
  cv::Vec3d tvec{0, 0, 0.25};
};

// The object's bottom face around its tag: a rectangle in the tag plane.
struct ObjectFace {
  cv::Size2d size_m{0.14, 0.05};  // along tag x, tag y
  cv::Point2d centre_m{0, 0};     // face centre in the tag frame
  double albedo = 0.85;
  double texture_amplitude = 0.03;  // relative, smooth value noise
  double texture_scale_m = 0.012;   // feature size of the texture
};

// A finger seen in front of everything: the set of image points within
// radius_px of the segment p0-p1 (p0 == p1 gives a disc).
struct CapsuleOccluder {
  cv::Point2d p0, p1;  // px, OpenCV convention (integer = pixel centre)
  double radius_px = 20;
  double albedo = 0.5;
};

struct EllipseOccluder {
  cv::Point2d centre;       // px
  cv::Size2d semi_axes_px;  // along the rotated x, y axes
  double angle_deg = 0;     // rotation of the x axis towards +v
  double albedo = 0.5;
};

struct TagScene {
  TagPlacement object_tag;
  ObjectFace face;
  std::vector<TagPlacement> distractors;  // each printed on white paper
  double distractor_margin_cells = 1.0;   // paper beyond the tag image
  std::vector<CapsuleOccluder> capsules;
  std::vector<EllipseOccluder> ellipses;
  double tag_black_albedo = 0.04;
  double tag_white_albedo = 0.88;
  double background_albedo = 0.27;  // the hand far behind
  double background_texture_amplitude = 0.15;
  double background_texture_scale_px = 40;
  uint64_t texture_seed = 1;  // textures are a pure function of this
};

struct Photometry {
  double white_level = 255;  // grey level of albedo 1 at gain 1
  double black_level = 0;    // added grey level (sensor offset)
  double gain = 1.0;         // global lighting change
  // Relative illumination change across the whole image width / height:
  // factor 1 + g[0] (u - cx) / W + g[1] (v - cy) / H.
  cv::Vec2d gradient{0, 0};
  double blur_sigma_px = 0;        // Gaussian optical blur, 0 = none
  cv::Vec2d motion_blur_px{0, 0};  // linear motion blur extent, 0 = none
  double noise_sigma = 0;          // additive Gaussian noise, grey levels
};

// A rolling shutter: rows [k rows_per_band, (k + 1) rows_per_band) see the
// planes (tags, object face) of scenes[k], each placed where they are when
// those rows are read; occluders come from the frame's own scene.
struct RowBands {
  int rows_per_band = 4;
  std::vector<TagScene> scenes;  // ceil(height / rows_per_band)
};

struct RenderedFrame {
  cv::Mat1b image;
  // Fraction of the object tag's detected quad area (in the image) covered
  // by occluders, in [0, 1].
  double occluded_fraction = 0;
  // Truth quad corners in the distorted image (OpenCV pixel convention), in
  // libapriltag's det->p order: tag frame (-s/2,+s/2), (+s/2,+s/2),
  // (+s/2,-s/2), (-s/2,-s/2).
  std::array<cv::Point2d, 4> tag_corners_px;
  bool tag_in_view = false;  // quad in front of the camera and inside
};

// Truth corners of a tag's detected quad in the distorted image, OpenCV
// pixel convention, libapriltag det->p order (see RenderedFrame).
std::array<cv::Point2d, 4> project_tag_corners(const CameraModel& camera,
                                               const TagPlacement& tag);

// Renders exact perspective images of planar tag scenes by inverse mapping:
// the undistorted ray of every pixel corner is computed once per camera;
// inside a pixel rays are interpolated bilinearly and intersected with each
// plane, and a pixel whose four corners do not see the same uniform region
// is box-filtered with supersampling x supersampling samples.
// Deterministic for a given scene, photometry and rng state, whatever the
// number of threads.
class TagRenderer {
 public:
  explicit TagRenderer(const CameraModel& camera, int supersampling = 8);

  // Draws one 64-bit value from rng (the noise seed of this frame).
  // With bands, the planes of each band of rows from its scene.
  RenderedFrame render(const TagScene& scene, const Photometry& photometry,
                       std::mt19937_64& rng,
                       const RowBands* bands = nullptr) const;

  // Scene albedo (occluders included) before lighting, blur and noise.
  // If given, tag_mask receives the per-pixel area coverage of the object
  // tag's detected quad (ignoring what hides it) and occluder_cover that of
  // the occluders.
  cv::Mat1f render_albedo(const TagScene& scene, cv::Mat1f* tag_mask = nullptr,
                          cv::Mat1f* occluder_cover = nullptr,
                          const RowBands* bands = nullptr) const;

  const CameraModel& camera() const { return camera_; }
  // Largest reprojection error of the precomputed pixel-corner rays, px.
  double ray_residual_px() const { return ray_residual_px_; }

 private:
  CameraModel camera_;
  int supersampling_;
  int grid_width_;               // width + 1 pixel corners per row
  std::vector<cv::Vec2f> rays_;  // (W+1)(H+1) undistorted normalised rays
  double max_ray_radius_ = 0;    // largest |ray| over the image
  double ray_residual_px_ = 0;
};

}  // namespace pushlab
