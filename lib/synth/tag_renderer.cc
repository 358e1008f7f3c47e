#include "pushlab/synth/tag_renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>

#include "pushlab/tag/tag_code.h"

namespace pushlab {
namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Smooth value noise in [-1, 1]: a periodic lattice of hashed values,
// smoothstep-blended, so textures are a pure function of (seed, position).
class ValueNoise {
 public:
  static constexpr int kPeriod = 64;

  explicit ValueNoise(uint64_t seed) : lattice_(kPeriod * kPeriod) {
    const uint64_t s = splitmix64(seed);
    for (int k = 0; k < kPeriod * kPeriod; ++k) {
      const uint64_t h = splitmix64(s ^ splitmix64(k));
      lattice_[k] = static_cast<float>(
          static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0);
    }
  }

  float operator()(double x, double y) const {
    const double fx = std::floor(x), fy = std::floor(y);
    const int ix = static_cast<int>(static_cast<int64_t>(fx) & (kPeriod - 1));
    const int iy = static_cast<int>(static_cast<int64_t>(fy) & (kPeriod - 1));
    const int ix1 = (ix + 1) & (kPeriod - 1), iy1 = (iy + 1) & (kPeriod - 1);
    float tx = static_cast<float>(x - fx), ty = static_cast<float>(y - fy);
    tx = tx * tx * (3 - 2 * tx);
    ty = ty * ty * (3 - 2 * ty);
    const float* r0 = &lattice_[iy * kPeriod];
    const float* r1 = &lattice_[iy1 * kPeriod];
    return (r0[ix] * (1 - tx) + r0[ix1] * tx) * (1 - ty) +
           (r1[ix] * (1 - tx) + r1[ix1] * tx) * ty;
  }

 private:
  std::vector<float> lattice_;
};

// One plane of the scene: a tag with its surround (the object face, or the
// paper a distractor is printed on).
struct Layer {
  cv::Matx33d hinv;        // normalised ray (x, y, 1) -> (a, b, 1) / depth
  TagCode pattern;         // lib/tag's cells; the geometry below is ours
  double inv_cell = 1;     // cells per metre
  double cell_origin = 0;  // cell coordinate of the tag centre
  double half_image = 0;   // half edge of the whole cell grid, metres
  double surround_x0 = 0, surround_x1 = 0, surround_y0 = 0, surround_y1 = 0;
  float surround_albedo = 1;
  float texture_amplitude = 0;
  double inv_texture_scale = 1;
  ValueNoise texture{0};                   // empty unless textured
  int bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;  // pixel-corner bounding box
};

constexpr int kMiss = -1;
constexpr int kSurround = 0;  // regions >= 1 are tag cell index + 1
constexpr int kCodeShift = 20;

// Region of the layer at plane point (a, b): kMiss, kSurround or cell + 1.
inline int layer_region(const Layer& layer, double a, double b) {
  const TagCode& p = layer.pattern;
  const double u = a * layer.inv_cell + layer.cell_origin;
  const double v = b * layer.inv_cell + layer.cell_origin;
  if (u >= 0 && v >= 0 && u < p.total_width && v < p.total_width) {
    const int c = static_cast<int>(u), r = static_cast<int>(v);
    if (p.at(r, c) != TagCell::kUndefined) {  // not a circle family corner
      return r * p.total_width + c + 1;
    }
  }
  if (a >= layer.surround_x0 && a < layer.surround_x1 &&
      b >= layer.surround_y0 && b < layer.surround_y1) {
    return kSurround;
  }
  return kMiss;
}

struct SceneContext {
  std::vector<Layer> layers;  // layers[0] = object face + object tag
  float tag_black = 0, tag_white = 1;
  float background_albedo = 0;
  float background_amplitude = 0;
  double inv_background_scale = 1;
  ValueNoise background_texture{0};
  double half_tag = 0;  // half edge of the object tag's detected quad
};

inline float region_albedo(const SceneContext& ctx, const Layer& layer,
                           int region, double a, double b) {
  if (region == kSurround) {
    if (layer.texture_amplitude == 0) return layer.surround_albedo;
    return layer.surround_albedo *
           (1 + layer.texture_amplitude *
                    layer.texture(a * layer.inv_texture_scale,
                                  b * layer.inv_texture_scale));
  }
  const int cell = region - 1;
  const TagCell value = layer.pattern.at(cell / layer.pattern.total_width,
                                         cell % layer.pattern.total_width);
  return value == TagCell::kWhite ? ctx.tag_white : ctx.tag_black;
}

inline float background_albedo(const SceneContext& ctx, double u, double v) {
  if (ctx.background_amplitude == 0) return ctx.background_albedo;
  const double s = ctx.inv_background_scale;
  const float n =
      0.7f * ctx.background_texture(u * s, v * s) +
      0.3f * ctx.background_texture(u * s * 3.1 + 17.3, v * s * 3.1);
  return ctx.background_albedo * (1 + ctx.background_amplitude * n);
}

struct Hit {
  int code = 0;  // 0 = background, else (layer + 1) << kCodeShift | region + 1
  int layer = -1;
  int region = kMiss;
  double a = 0, b = 0;
};

// Nearest layer whose region contains the ray (x, y, 1); in_box(layer) tells
// whether the pixel corner (or pixel) is inside that layer's bounding box.
template <typename InBox>
inline Hit visible(const SceneContext& ctx, double x, double y, InBox in_box) {
  Hit hit;
  double best_w = 0;
  for (size_t l = 0; l < ctx.layers.size(); ++l) {
    const Layer& layer = ctx.layers[l];
    if (!in_box(layer)) continue;
    const cv::Matx33d& h = layer.hinv;
    const double w = h(2, 0) * x + h(2, 1) * y + h(2, 2);
    if (w <= best_w) continue;  // behind the camera or behind a nearer hit
    const double a = (h(0, 0) * x + h(0, 1) * y + h(0, 2)) / w;
    const double b = (h(1, 0) * x + h(1, 1) * y + h(1, 2)) / w;
    const int region = layer_region(layer, a, b);
    if (region == kMiss) continue;
    best_w = w;
    hit.layer = static_cast<int>(l);
    hit.region = region;
    hit.a = a;
    hit.b = b;
  }
  if (hit.layer >= 0) {
    hit.code = ((hit.layer + 1) << kCodeShift) | (hit.region + 1);
  }
  return hit;
}

inline bool in_object_quad(const SceneContext& ctx, double x, double y) {
  const cv::Matx33d& h = ctx.layers[0].hinv;
  const double w = h(2, 0) * x + h(2, 1) * y + h(2, 2);
  if (w <= 0) return false;
  const double a = (h(0, 0) * x + h(0, 1) * y + h(0, 2)) / w;
  const double b = (h(1, 0) * x + h(1, 1) * y + h(1, 2)) / w;
  return std::abs(a) <= ctx.half_tag && std::abs(b) <= ctx.half_tag;
}

cv::Matx33d rotation(const cv::Vec3d& rvec) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  return r;
}

// The tag's cells and its surround on the layer's plane, in metres: the
// object face around the object tag, or the white paper of a distractor.
Layer make_layer_content(const TagScene& scene, const TagPlacement& tag,
                         bool object, float paper_albedo) {
  Layer layer;
  layer.pattern = tag_code(TagFamily(tag.family), tag.id);
  // The detected quad (edge size_m) is the centred width_at_border cells.
  const double cell = tag.size_m / layer.pattern.width_at_border;
  const int border_start =
      (layer.pattern.total_width - layer.pattern.width_at_border) / 2;
  layer.inv_cell = 1 / cell;
  layer.cell_origin = border_start + layer.pattern.width_at_border / 2.0;
  layer.half_image = layer.pattern.total_width * cell / 2;
  if (object) {
    const ObjectFace& f = scene.face;
    layer.surround_x0 = f.centre_m.x - f.size_m.width / 2;
    layer.surround_x1 = f.centre_m.x + f.size_m.width / 2;
    layer.surround_y0 = f.centre_m.y - f.size_m.height / 2;
    layer.surround_y1 = f.centre_m.y + f.size_m.height / 2;
    layer.surround_albedo = static_cast<float>(f.albedo);
    layer.texture_amplitude = static_cast<float>(f.texture_amplitude);
    layer.inv_texture_scale = 1 / f.texture_scale_m;
    layer.texture = ValueNoise(scene.texture_seed * 2);
  } else {
    const double half = layer.half_image + scene.distractor_margin_cells * cell;
    layer.surround_x0 = layer.surround_y0 = -half;
    layer.surround_x1 = layer.surround_y1 = half;
    layer.surround_albedo = paper_albedo;
  }
  return layer;
}

// Normalised rays of the layer's outline (tag image and surround, 32 points
// per edge), or nothing when part of it is behind the camera or so far out
// of the field of view that the distortion polynomial may fold back.
std::optional<std::vector<cv::Point3d>> outline_rays(const Layer& layer,
                                                     const TagPlacement& tag,
                                                     double max_ray_radius) {
  const cv::Matx33d r = rotation(tag.rvec);
  const double x0 = std::min(layer.surround_x0, -layer.half_image);
  const double x1 = std::max(layer.surround_x1, layer.half_image);
  const double y0 = std::min(layer.surround_y0, -layer.half_image);
  const double y1 = std::max(layer.surround_y1, layer.half_image);
  std::vector<cv::Point3d> rays;
  constexpr int kSteps = 32;
  for (int e = 0; e < 4; ++e) {
    for (int k = 0; k < kSteps; ++k) {
      const double s = static_cast<double>(k) / kSteps;
      const double a = e == 0   ? x0 + s * (x1 - x0)
                       : e == 1 ? x1
                       : e == 2 ? x1 - s * (x1 - x0)
                                : x0;
      const double b = e == 0   ? y0
                       : e == 1 ? y0 + s * (y1 - y0)
                       : e == 2 ? y1
                                : y1 - s * (y1 - y0);
      const cv::Vec3d p = r * cv::Vec3d(a, b, 0) + tag.tvec;
      if (p[2] < 1e-6) return std::nullopt;
      const double x = p[0] / p[2], y = p[1] / p[2];
      if (std::hypot(x, y) > 1.2 * max_ray_radius) return std::nullopt;
      rays.emplace_back(x, y, 1.0);
    }
  }
  return rays;
}

// Conservative pixel-corner bounding box of the layer: that of its
// projected outline, or the whole image when the outline cannot be
// projected.
void set_pixel_box(const CameraModel& camera, double max_ray_radius,
                   const TagPlacement& tag, Layer& layer) {
  const int width = camera.width, height = camera.height;
  const std::optional<std::vector<cv::Point3d>> rays =
      outline_rays(layer, tag, max_ray_radius);
  if (!rays) {
    layer.bx0 = 0;
    layer.bx1 = width;
    layer.by0 = 0;
    layer.by1 = height;
    return;
  }
  std::vector<cv::Point2d> px;
  cv::projectPoints(*rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    camera.camera_matrix, camera.distortion, px);
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (const cv::Point2d& p : px) {
    u0 = std::min(u0, p.x);
    u1 = std::max(u1, p.x);
    v0 = std::min(v0, p.y);
    v1 = std::max(v1, p.y);
  }
  // Corner i sits at u = i - 0.5; keep a 2 px margin.
  auto clampi = [](double v, int hi) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(hi)));
  };
  layer.bx0 = clampi(std::floor(u0 + 0.5) - 2, width);
  layer.bx1 = clampi(std::ceil(u1 + 0.5) + 2, width);
  layer.by0 = clampi(std::floor(v0 + 0.5) - 2, height);
  layer.by1 = clampi(std::ceil(v1 + 0.5) + 2, height);
}

// The layer of one tag, or nothing when its plane is seen edge-on.
std::optional<Layer> make_layer(const CameraModel& camera,
                                double max_ray_radius, const TagScene& scene,
                                const TagPlacement& tag, bool object,
                                float paper_albedo) {
  Layer layer = make_layer_content(scene, tag, object, paper_albedo);
  const cv::Matx33d r = rotation(tag.rvec);
  const cv::Matx33d h(r(0, 0), r(0, 1), tag.tvec[0], r(1, 0), r(1, 1),
                      tag.tvec[1], r(2, 0), r(2, 1), tag.tvec[2]);
  if (std::abs(cv::determinant(h)) < 1e-12) return std::nullopt;
  layer.hinv = h.inv();
  set_pixel_box(camera, max_ray_radius, tag, layer);
  return layer;
}

// Everything of the scene but the occluders, which are composited in image
// space afterwards.
SceneContext make_scene_context(const CameraModel& camera,
                                double max_ray_radius, const TagScene& scene) {
  SceneContext ctx;
  ctx.tag_black = static_cast<float>(scene.tag_black_albedo);
  ctx.tag_white = static_cast<float>(scene.tag_white_albedo);
  ctx.background_albedo = static_cast<float>(scene.background_albedo);
  ctx.background_amplitude =
      static_cast<float>(scene.background_texture_amplitude);
  ctx.inv_background_scale = 1.0 / scene.background_texture_scale_px;
  ctx.background_texture = ValueNoise(scene.texture_seed * 2 + 1);
  ctx.half_tag = scene.object_tag.size_m / 2;

  std::optional<Layer> object = make_layer(
      camera, max_ray_radius, scene, scene.object_tag, true, ctx.tag_white);
  if (object) {
    ctx.layers.push_back(std::move(*object));
  } else {
    // Object plane through the camera centre: nothing of it is visible. Keep
    // an empty layer so layers[0] stays the object.
    Layer layer;
    layer.pattern =
        tag_code(TagFamily(scene.object_tag.family), scene.object_tag.id);
    layer.hinv = cv::Matx33d::zeros();
    ctx.layers.push_back(std::move(layer));
  }
  for (const TagPlacement& d : scene.distractors) {
    std::optional<Layer> layer =
        make_layer(camera, max_ray_radius, scene, d, false, ctx.tag_white);
    if (layer) ctx.layers.push_back(std::move(*layer));
  }
  return ctx;
}

// The precomputed undistorted rays of the pixel corners, grid_width a row.
struct CornerRays {
  const cv::Vec2f* rays;
  int grid_width;

  const cv::Vec2f* row(int j) const {
    return rays + static_cast<size_t>(j) * grid_width;
  }
};

struct Supersampling {
  explicit Supersampling(int n)
      : s(n), inv_s(1.0 / n), inv_s2(static_cast<float>(inv_s * inv_s)) {}
  int s;  // samples per pixel along each axis
  double inv_s;
  float inv_s2;
};

// What every pixel corner of one row sees: the region code of visible() and
// whether it is inside the object tag's quad.
struct CornerRow {
  explicit CornerRow(int grid_width) : codes(grid_width), quad(grid_width) {}
  std::vector<int> codes;
  std::vector<uint8_t> quad;
};

void scan_corner_row(const SceneContext& ctx, const CornerRays& grid, int j,
                     CornerRow& row) {
  const cv::Vec2f* ray = grid.row(j);
  for (int i = 0; i < grid.grid_width; ++i) {
    const double x = ray[i][0], y = ray[i][1];
    row.codes[i] =
        visible(ctx, x, y, [&](const Layer& l) {
          return i >= l.bx0 && i <= l.bx1 && j >= l.by0 && j <= l.by1;
        }).code;
    row.quad[i] = in_object_quad(ctx, x, y);
  }
}

// Albedo of pixel (i, j) whose four corners all see region code c: a convex
// uniform region, so (up to sub-pixel corners of it) the whole pixel does.
// ray0/ray1 are the corner rays of rows j and j + 1.
inline float uniform_pixel_albedo(const SceneContext& ctx, int c,
                                  const cv::Vec2f* ray0, const cv::Vec2f* ray1,
                                  int i, int j) {
  if (c == 0) return background_albedo(ctx, i, j);
  const int l = (c >> kCodeShift) - 1;
  const int region = (c & ((1 << kCodeShift) - 1)) - 1;
  const Layer& layer = ctx.layers[l];
  if (region != kSurround || layer.texture_amplitude == 0) {
    return region_albedo(ctx, layer, region, 0, 0);
  }
  // A textured surround: sample it at the pixel centre.
  const double x =
      0.25 * (ray0[i][0] + ray0[i + 1][0] + ray1[i][0] + ray1[i + 1][0]);
  const double y =
      0.25 * (ray0[i][1] + ray0[i + 1][1] + ray1[i][1] + ray1[i + 1][1]);
  const cv::Matx33d& h = layer.hinv;
  const double w = h(2, 0) * x + h(2, 1) * y + h(2, 2);
  const double a = (h(0, 0) * x + h(0, 1) * y + h(0, 2)) / w;
  const double b = (h(1, 0) * x + h(1, 1) * y + h(1, 2)) / w;
  return region_albedo(ctx, layer, region, a, b);
}

// Albedo of an edge pixel (i, j), box-filtered by supersampling with rays
// interpolated bilinearly between the exact corner rays; *quad_cover
// receives the fraction of samples inside the object tag's quad.
float supersampled_pixel_albedo(const SceneContext& ctx,
                                const Supersampling& ss, const cv::Vec2f* ray0,
                                const cv::Vec2f* ray1, int i, int j,
                                float* quad_cover) {
  auto in_box = [&](const Layer& l) {
    return i >= l.bx0 && i + 1 <= l.bx1 && j >= l.by0 && j + 1 <= l.by1;
  };
  float sum = 0;
  int inside = 0;
  for (int sy = 0; sy < ss.s; ++sy) {
    const double fy = (sy + 0.5) * ss.inv_s;
    const double lx = ray0[i][0] + fy * (ray1[i][0] - ray0[i][0]);
    const double ly = ray0[i][1] + fy * (ray1[i][1] - ray0[i][1]);
    const double rx = ray0[i + 1][0] + fy * (ray1[i + 1][0] - ray0[i + 1][0]);
    const double ry = ray0[i + 1][1] + fy * (ray1[i + 1][1] - ray0[i + 1][1]);
    for (int sx = 0; sx < ss.s; ++sx) {
      const double fx = (sx + 0.5) * ss.inv_s;
      const double x = lx + fx * (rx - lx);
      const double y = ly + fx * (ry - ly);
      const Hit hit = visible(ctx, x, y, in_box);
      if (hit.layer < 0) {
        sum += background_albedo(ctx, i - 0.5 + fx, j - 0.5 + fy);
      } else {
        sum +=
            region_albedo(ctx, ctx.layers[hit.layer], hit.region, hit.a, hit.b);
      }
      inside += in_object_quad(ctx, x, y);
    }
  }
  *quad_cover = inside * ss.inv_s2;
  return sum * ss.inv_s2;
}

// Rows [j0, j1) of the scene albedo and of the object quad's coverage. Each
// row of pixel corners is traced once and shared by the pixels above and
// below it.
void render_rows(const SceneContext& ctx, const CornerRays& grid,
                 const Supersampling& ss, int j0, int j1, cv::Mat1f& albedo,
                 cv::Mat1f& mask) {
  const int width = albedo.cols;
  CornerRow rows[2] = {CornerRow(grid.grid_width), CornerRow(grid.grid_width)};
  int top = 0;
  scan_corner_row(ctx, grid, j0, rows[top]);
  for (int j = j0; j < j1; ++j) {
    const int bottom = 1 - top;
    scan_corner_row(ctx, grid, j + 1, rows[bottom]);
    const CornerRow& t = rows[top];
    const CornerRow& b = rows[bottom];
    const cv::Vec2f* ray0 = grid.row(j);
    const cv::Vec2f* ray1 = ray0 + grid.grid_width;
    float* out = albedo[j];
    float* out_mask = mask[j];
    for (int i = 0; i < width; ++i) {
      const int c = t.codes[i];
      const uint8_t q = t.quad[i];
      if (c == t.codes[i + 1] && c == b.codes[i] && c == b.codes[i + 1] &&
          q == t.quad[i + 1] && q == b.quad[i] && q == b.quad[i + 1]) {
        out_mask[i] = q;
        out[i] = uniform_pixel_albedo(ctx, c, ray0, ray1, i, j);
      } else {
        out[i] =
            supersampled_pixel_albedo(ctx, ss, ray0, ray1, i, j, &out_mask[i]);
      }
    }
    top = bottom;
  }
}

// Blends an occluder of albedo value over the pixels of box, antialiased
// with a 1 px linear ramp on its signed distance distance_at(u, v); cover,
// unless empty, accumulates the occluders' coverage.
template <typename Distance>
void composite_occluder(cv::Rect box, float value, Distance distance_at,
                        cv::Mat1f& albedo, cv::Mat1f& cover) {
  box &= cv::Rect(0, 0, albedo.cols, albedo.rows);
  for (int v = box.y; v < box.y + box.height; ++v) {
    for (int u = box.x; u < box.x + box.width; ++u) {
      const float cov =
          static_cast<float>(std::clamp(0.5 - distance_at(u, v), 0.0, 1.0));
      if (cov <= 0) continue;
      albedo(v, u) += cov * (value - albedo(v, u));
      if (!cover.empty()) cover(v, u) += cov * (1 - cover(v, u));
    }
  }
}

void composite_capsule(const CapsuleOccluder& o, cv::Mat1f& albedo,
                       cv::Mat1f& cover) {
  const double r = o.radius_px;
  const cv::Rect box(
      cv::Point(static_cast<int>(std::floor(std::min(o.p0.x, o.p1.x) - r - 2)),
                static_cast<int>(std::floor(std::min(o.p0.y, o.p1.y) - r - 2))),
      cv::Point(static_cast<int>(std::ceil(std::max(o.p0.x, o.p1.x) + r + 3)),
                static_cast<int>(std::ceil(std::max(o.p0.y, o.p1.y) + r + 3))));
  const cv::Point2d d = o.p1 - o.p0;
  const double len2 = d.dot(d);
  composite_occluder(
      box, static_cast<float>(o.albedo),
      [&](int u, int v) {
        const cv::Point2d p(u - o.p0.x, v - o.p0.y);
        const double t = len2 > 0 ? std::clamp(p.dot(d) / len2, 0.0, 1.0) : 0.0;
        return cv::norm(p - t * d) - r;
      },
      albedo, cover);
}

void composite_ellipse(const EllipseOccluder& o, cv::Mat1f& albedo,
                       cv::Mat1f& cover) {
  const double a = o.semi_axes_px.width, b = o.semi_axes_px.height;
  if (a <= 0 || b <= 0) return;
  const double r = std::max(a, b);
  const cv::Rect box(
      cv::Point(static_cast<int>(std::floor(o.centre.x - r - 2)),
                static_cast<int>(std::floor(o.centre.y - r - 2))),
      cv::Point(static_cast<int>(std::ceil(o.centre.x + r + 3)),
                static_cast<int>(std::ceil(o.centre.y + r + 3))));
  const double c = std::cos(o.angle_deg * CV_PI / 180);
  const double sn = std::sin(o.angle_deg * CV_PI / 180);
  composite_occluder(
      box, static_cast<float>(o.albedo),
      [&](int u, int v) {
        const double dx = u - o.centre.x, dy = v - o.centre.y;
        const double x = c * dx + sn * dy, y = -sn * dx + c * dy;
        const double f = std::hypot(x / a, y / b);
        if (f < 1e-9) return -r;
        // First-order signed distance to the ellipse f = 1.
        const double g = std::hypot(x / (a * a * f), y / (b * b * f));
        return (f - 1) / g;
      },
      albedo, cover);
}

// Whether the object tag's quad is in front of the camera and inside the
// image (corners: its projected corners).
bool tag_in_view(const CameraModel& camera, double max_ray_radius,
                 const TagPlacement& tag,
                 const std::array<cv::Point2d, 4>& corners) {
  const int width = camera.width, height = camera.height;
  const cv::Matx33d r = rotation(tag.rvec);
  const double h = tag.size_m / 2;
  bool ok = true;
  const double corner_xy[4][2] = {{-h, h}, {h, h}, {h, -h}, {-h, -h}};
  for (int k = 0; k < 4; ++k) {
    const cv::Vec3d p =
        r * cv::Vec3d(corner_xy[k][0], corner_xy[k][1], 0) + tag.tvec;
    const cv::Point2d& c = corners[k];
    ok = ok && p[2] > 0 &&
         std::hypot(p[0] / p[2], p[1] / p[2]) <= max_ray_radius &&
         c.x >= -0.5 && c.y >= -0.5 && c.x <= width - 0.5 &&
         c.y <= height - 0.5;
  }
  return ok;
}

// Grey levels of the lit scene. Lighting acts on the scene, before the
// optics blur it.
cv::Mat1f lit_image(const CameraModel& camera, const Photometry& photometry,
                    const cv::Mat1f& albedo) {
  const int width = camera.width, height = camera.height;
  cv::Mat1f grey(height, width);
  const double cx = camera.cx(), cy = camera.cy();
  const double scale = photometry.white_level * photometry.gain;
  tbb::parallel_for(
      tbb::blocked_range<int>(0, height, 16),
      [&](const tbb::blocked_range<int>& range) {
        for (int v = range.begin(); v < range.end(); ++v) {
          const double row_light =
              1 + photometry.gradient[1] * (v - cy) / height;
          const float* in = albedo[v];
          float* out = grey[v];
          for (int u = 0; u < width; ++u) {
            const double light =
                row_light + photometry.gradient[0] * (u - cx) / width;
            out[u] = static_cast<float>(photometry.black_level +
                                        scale * std::max(light, 0.0) * in[u]);
          }
        }
      });
  return grey;
}

// Box blur along the motion segment extent (px), drawn with bilinear
// splats, normalised to sum 1.
cv::Mat1f motion_blur_kernel(const cv::Vec2d& extent) {
  const double motion = cv::norm(extent);
  const int half = static_cast<int>(std::ceil(motion / 2)) + 1;
  cv::Mat1f kernel(2 * half + 1, 2 * half + 1, 0.0f);
  const int steps = std::max(8, static_cast<int>(std::ceil(motion * 8)));
  for (int k = 0; k < steps; ++k) {
    const double t = (k + 0.5) / steps - 0.5;
    const double x = half + t * extent[0];
    const double y = half + t * extent[1];
    const int x0 = static_cast<int>(std::floor(x));
    const int y0 = static_cast<int>(std::floor(y));
    const float fx = static_cast<float>(x - x0),
                fy = static_cast<float>(y - y0);
    kernel(y0, x0) += (1 - fx) * (1 - fy);
    kernel(y0, x0 + 1) += fx * (1 - fy);
    kernel(y0 + 1, x0) += (1 - fx) * fy;
    kernel(y0 + 1, x0 + 1) += fx * fy;
  }
  kernel /= cv::sum(kernel)[0];
  return kernel;
}

// The 8-bit image of grey plus Gaussian noise of sigma grey levels:
// per-pixel counter-based normals (Box-Muller on a hash of the frame seed
// and pixel index), so the result does not depend on threads.
cv::Mat1b add_noise(const cv::Mat1f& grey, double sigma, uint64_t noise_seed) {
  const int width = grey.cols, height = grey.rows;
  cv::Mat1b image(height, width);
  const float sigma_f = static_cast<float>(sigma);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, height, 16),
      [&](const tbb::blocked_range<int>& range) {
        for (int v = range.begin(); v < range.end(); ++v) {
          const float* in = grey[v];
          uint8_t* out = image[v];
          for (int u = 0; u < width; u += 2) {
            float n0 = 0, n1 = 0;
            if (sigma > 0) {
              const uint64_t h =
                  splitmix64(noise_seed ^
                             splitmix64(static_cast<uint64_t>(v) * width + u));
              // u1 in (0, 1] from 32 bits: tails reach 6.7 sigma.
              const float u1 = ((h >> 32) + 0.5f) * (1.0f / 4294967296.0f);
              const float u2 = static_cast<float>(h & 0xffffffffULL) *
                               (1.0f / 4294967296.0f);
              const float rad = sigma_f * std::sqrt(-2 * std::log(u1));
              n0 = rad * std::cos(6.2831853f * u2);
              n1 = rad * std::sin(6.2831853f * u2);
            }
            out[u] = cv::saturate_cast<uint8_t>(in[u] + n0);
            if (u + 1 < width) {
              out[u + 1] = cv::saturate_cast<uint8_t>(in[u + 1] + n1);
            }
          }
        }
      });
  return image;
}

}  // namespace

std::array<cv::Point2d, 4> project_tag_corners(const CameraModel& camera,
                                               const TagPlacement& tag) {
  const double s = tag.size_m / 2;
  const std::vector<cv::Point3d> object = {
      {-s, s, 0}, {s, s, 0}, {s, -s, 0}, {-s, -s, 0}};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, tag.rvec, tag.tvec, camera.camera_matrix,
                    camera.distortion, image);
  return {image[0], image[1], image[2], image[3]};
}

TagRenderer::TagRenderer(const CameraModel& camera, int supersampling)
    : camera_(camera), supersampling_(supersampling) {
  if (camera.width <= 0 || camera.height <= 0) {
    throw std::invalid_argument("TagRenderer: camera size must be positive");
  }
  if (supersampling < 1 || supersampling > 32) {
    throw std::invalid_argument("TagRenderer: supersampling must be 1..32");
  }
  grid_width_ = camera.width + 1;
  const int grid_height = camera.height + 1;
  // Pixel corners: pixel (u, v) covers [u - 0.5, u + 0.5] x [v - 0.5, v + 0.5].
  std::vector<cv::Point2d> corners;
  corners.reserve(static_cast<size_t>(grid_width_) * grid_height);
  for (int j = 0; j < grid_height; ++j) {
    for (int i = 0; i < grid_width_; ++i)
      corners.emplace_back(i - 0.5, j - 0.5);
  }
  std::vector<cv::Point2d> undistorted;
  // The default 5 iterations are far from exact for real lenses.
  cv::undistortPoints(
      corners, undistorted, camera.camera_matrix, camera.distortion,
      cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100,
                       1e-10));
  // Check what we got: reproject every ray through the distortion model.
  std::vector<cv::Point3d> rays3;
  rays3.reserve(undistorted.size());
  for (const cv::Point2d& p : undistorted) rays3.emplace_back(p.x, p.y, 1.0);
  std::vector<cv::Point2d> reprojected;
  cv::projectPoints(rays3, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    camera.camera_matrix, camera.distortion, reprojected);
  rays_.resize(undistorted.size());
  for (size_t k = 0; k < undistorted.size(); ++k) {
    rays_[k] = cv::Vec2f(static_cast<float>(undistorted[k].x),
                         static_cast<float>(undistorted[k].y));
    ray_residual_px_ =
        std::max(ray_residual_px_, cv::norm(reprojected[k] - corners[k]));
    max_ray_radius_ = std::max(max_ray_radius_, cv::norm(undistorted[k]));
  }
}

cv::Mat1f TagRenderer::render_albedo(const TagScene& scene, cv::Mat1f* tag_mask,
                                     cv::Mat1f* occluder_cover,
                                     const RowBands* bands) const {
  const int width = camera_.width, height = camera_.height;
  cv::Mat1f albedo(height, width);
  cv::Mat1f mask(height, width);
  const CornerRays grid{rays_.data(), grid_width_};
  const Supersampling ss(supersampling_);
  if (bands != nullptr) {
    const int rows = std::max(1, bands->rows_per_band);
    const int count = (height + rows - 1) / rows;
    if (static_cast<int>(bands->scenes.size()) < count) {
      throw std::invalid_argument("RowBands: fewer scenes than bands of rows");
    }
    tbb::parallel_for(0, count, [&](int k) {
      const SceneContext ctx =
          make_scene_context(camera_, max_ray_radius_, bands->scenes[k]);
      render_rows(ctx, grid, ss, k * rows, std::min(height, (k + 1) * rows),
                  albedo, mask);
    });
  } else {
    const SceneContext ctx =
        make_scene_context(camera_, max_ray_radius_, scene);
    tbb::parallel_for(tbb::blocked_range<int>(0, height, 8),
                      [&](const tbb::blocked_range<int>& range) {
                        render_rows(ctx, grid, ss, range.begin(), range.end(),
                                    albedo, mask);
                      });
  }

  // Occluders (fingers) are in front of everything.
  cv::Mat1f cover;
  if (occluder_cover != nullptr) cover = cv::Mat1f(height, width, 0.0f);
  for (const CapsuleOccluder& o : scene.capsules) {
    composite_capsule(o, albedo, cover);
  }
  for (const EllipseOccluder& o : scene.ellipses) {
    composite_ellipse(o, albedo, cover);
  }
  if (tag_mask != nullptr) *tag_mask = mask;
  if (occluder_cover != nullptr) *occluder_cover = cover;
  return albedo;
}

RenderedFrame TagRenderer::render(const TagScene& scene,
                                  const Photometry& photometry,
                                  std::mt19937_64& rng,
                                  const RowBands* bands) const {
  const uint64_t noise_seed = rng();
  RenderedFrame frame;

  cv::Mat1f mask, cover;
  const cv::Mat1f albedo = render_albedo(scene, &mask, &cover, bands);
  const double tag_area = cv::sum(mask)[0];
  frame.occluded_fraction =
      tag_area > 0 ? std::clamp(mask.dot(cover) / tag_area, 0.0, 1.0) : 0.0;

  frame.tag_corners_px = project_tag_corners(camera_, scene.object_tag);
  frame.tag_in_view = tag_in_view(camera_, max_ray_radius_, scene.object_tag,
                                  frame.tag_corners_px);

  cv::Mat1f grey = lit_image(camera_, photometry, albedo);
  if (photometry.blur_sigma_px > 0) {
    cv::GaussianBlur(grey, grey, cv::Size(0, 0), photometry.blur_sigma_px,
                     photometry.blur_sigma_px, cv::BORDER_REFLECT);
  }
  if (cv::norm(photometry.motion_blur_px) > 1e-3) {
    cv::filter2D(grey, grey, -1, motion_blur_kernel(photometry.motion_blur_px),
                 cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  }
  frame.image = add_noise(grey, photometry.noise_sigma, noise_seed);
  return frame;
}

}  // namespace pushlab
