#include "pushlab/track/photometric_refinement.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "pushlab/track/photometric_model.h"
#include "pushlab/track/photometric_scan.h"

namespace pushlab {
namespace {

constexpr int kP = kPhotometricParameters;
using Vector13 = Eigen::Matrix<double, kP, 1>;
using Matrix13 = Eigen::Matrix<double, kP, kP>;

FrameContext make_frame_context(const TagPose& init, const TagTemplate& tag,
                                double size_m) {
  FrameContext context;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) context.r0[3 * a + b] = init.rotation(a, b);
    context.t0[a] = init.translation(a);
  }
  context.cell_m = tag.cell_size(size_m);
  context.half_n = 0.5 * tag.total_width;
  context.half_size = 0.5 * size_m;
  context.tag = &tag;
  return context;
}

double median(std::vector<double>& values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2,
                   values.end());
  return values[values.size() / 2];
}

constexpr size_t kMinPixels = 200;

// The covariance's scale over the residual-based s^2 H^-1 of n pixels:
// model_error_factor^2 at model_error_pixels, and (n / model_error_pixels)
// ^(1/4) times that otherwise. With half the pixels the errors grow by ~10 %
// (visp-rbt-a and rendered sessions alike) where the clustered covariance
// grows by ~20 %: the part of the error fixed by the view does not average
// down over more pixels (docs/methods.md section 9, "Its covariance").
// Measured between ~980 and 2000 pixels, the ratio is held at the ends of
// that range outside it.
double model_error_scale(const PhotometricOptions& o, size_t n) {
  const double k2 = o.model_error_factor * o.model_error_factor;
  if (!(o.model_error_pixels > 0)) return k2;
  const double ratio =
      std::clamp(static_cast<double>(n) / o.model_error_pixels, 0.5, 1.0);
  return k2 * std::pow(ratio, 0.25);
}

// How far beyond a start's neighbourhood the first round must end for the
// refinement to stop there. Over the ~30,000 refinements of the bench and
// test sessions, the later rounds brought none more than 0.0053 rad back
// toward its start, and no first round moved the translation by more than
// 2.3 % of the tag (the neighbourhood allows 20 %).
constexpr double kStopMarginRad = 0.01;
constexpr double kStopMarginTranslation = 1.25;  // times the neighbourhood's

// Whether the first round's perturbation (omega, dt) of the start is
// clearly outside the neighbourhood.
bool clearly_outside(const StartNeighbourhood& neighbourhood,
                     const PhotometricParameters& x) {
  const Eigen::Vector3d omega(x[kOmega], x[kOmega + 1], x[kOmega + 2]);
  const Eigen::Vector3d dt(x[kDt], x[kDt + 1], x[kDt + 2]);
  // The angle of Exp(omega), as StartNeighbourhood::contains measures it
  // (|omega| folded into [0, pi]).
  const double turns = std::fmod(omega.norm(), 2 * M_PI);
  const double angle = std::min(turns, 2 * M_PI - turns);
  return angle > neighbourhood.rotation_rad + kStopMarginRad ||
         dt.norm() > neighbourhood.translation_m * kStopMarginTranslation;
}

// The first IRLS round uses the pixels whose key has these two bits zero.
bool in_coarse_quarter(const PixelData& pixel) {
  return (pixel.key >> 30) == 0;
}

// The blur in [0.05, 3] px; |c| <= 1 keeps the tone curve monotonic.
struct Bounds {
  double sigma_min, sigma_max;
  void project(PhotometricParameters& x) const {
    for (int k = 0; k < 2; ++k) {
      x[kSigma + k] = std::clamp(x[kSigma + k], sigma_min, sigma_max);
    }
    x[kPhoto + 4] = std::clamp(x[kPhoto + 4], -1.0, 1.0);
  }
};

// Levenberg-Marquardt for this small dense problem (13 parameters, ~1000
// pixels): the normal equations are built in fixed-size blocks and solved
// with the damping mu diag(J^T W J); bounds by projecting the step. A
// general solver's machinery per frame cost more than the pixels (issue
// 21). The model holds its evaluation at x on return; false when the cost
// is not finite there.
bool levenberg_marquardt(PixelModel& model, const std::vector<double>& weights,
                         const Bounds& bounds, int max_iterations,
                         PhotometricParameters& x, int* iterations) {
  PixelModel::NormalEquations ne = model.normal_equations(weights);
  if (!std::isfinite(ne.cost)) return false;
  // Gauss-Newton steps (mu = 0) until one fails: damping from the start
  // shrank the steps along the weak tilt-depth direction, which then kept
  // its start (issue 21's follower amplified that into drift).
  double mu = 0;
  *iterations = 0;
  while (*iterations < max_iterations) {
    ++*iterations;
    Matrix13 a = ne.information;
    a.diagonal() += mu * ne.information.diagonal().cwiseMax(1e-6);
    const Vector13 step = -a.ldlt().solve(ne.gradient);
    if (!step.allFinite()) return true;  // x stays, with its evaluation
    PhotometricParameters trial = x;
    for (int k = 0; k < kP; ++k) trial[k] += step[k];
    bounds.project(trial);
    double moved = 0, size = 0;
    for (int k = 0; k < kP; ++k) {
      moved += (trial[k] - x[k]) * (trial[k] - x[k]);
      size += x[k] * x[k];
    }
    if (std::sqrt(moved) <= 1e-8 * (std::sqrt(size) + 1e-8)) break;
    // The decrease the quadratic model predicts for the step: when it is
    // this small the step is a few hundredths of a standard error, and
    // evaluating it (the largest cost of an iteration) gains nothing.
    Vector13 taken;
    for (int k = 0; k < kP; ++k) taken[k] = trial[k] - x[k];
    const double predicted =
        -(ne.gradient.dot(taken) + 0.5 * taken.dot(ne.information * taken));
    if (mu == 0 && predicted < 1e-5 * ne.cost) break;
    model.save();
    model.evaluate(trial);
    const PixelModel::NormalEquations next = model.normal_equations(weights);
    if (std::isfinite(next.cost) && next.cost < ne.cost) {
      // A step changing the cost by less than 1e-4 of it is ~0.1 standard
      // error of the pose for 500 pixels.
      const bool converged = ne.cost - next.cost < 1e-4 * ne.cost;
      x = trial;
      ne = next;
      mu = mu < 1e-9 ? 0 : mu / 3;
      if (converged) break;
    } else {
      model.restore();
      mu = std::max(4 * mu, 1e-4);
      if (mu > 1e12) break;
    }
  }
  return true;
}

// One refinement: IRLS rounds of Levenberg-Marquardt with fixed Cauchy
// weights, re-estimated between rounds, over the pixels near the edges
// where the start pose puts them.
class IrlsSolve {
 public:
  IrlsSolve(const FrameContext& context, const PhotometricOptions& options,
            double cell_px)
      : context_(context),
        options_(options),
        bounds_{0.05 / cell_px, 3.0 / cell_px},
        s2_(options.loss_scale * options.loss_scale) {}

  // Starts at the pose of the context with these photometric levels.
  void start(double black_level, double white_level, double sigma) {
    x_.fill(0);
    x_[kPhoto] = black_level;
    x_[kPhoto + 1] = white_level - black_level;
    x_[kSigma] = x_[kSigma + 1] = sigma;
  }
  // One round on these pixels: weights from the residuals at the current
  // parameters, then the solve.
  bool round(std::vector<PixelData> pixels, int max_iterations);
  // The final weights, robust cost and residual scatter at the solution.
  void finish();

  // Covariance of the pose perturbation (omega, dt): the model-based one
  // (residual variance times H^-1, times model_error_scale)
  // and how much larger the line-clustered sandwich is. None when the
  // information matrix is singular.
  struct PoseCovariance {
    Eigen::Matrix<double, 6, 6> model;
    double inflation = 1;
  };
  std::optional<PoseCovariance> pose_covariance() const;
  // d (omega, dt) / d s at the solution, s the ray shift per image row
  // (PhotometricResult::shear); fy in pixels. Columns 0-1: a shear about
  // the principal row; 2-3: a shift of every ray by s.
  Eigen::Matrix<double, 6, 4> shear_sensitivity(double fy) const;

  const PhotometricParameters& x() const { return x_; }
  double sigma() const { return std::sqrt(x_[kSigma] * x_[kSigma + 1]); }
  double robust_cost() const { return robust_cost_; }
  double residual_sd() const { return residual_sd_; }
  int iterations() const { return iterations_; }
  size_t pixel_count() const { return pixels_.size(); }

 private:
  void reweight(bool cost);
  Eigen::MatrixXd clustered_score_covariance(
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kP,
                                           Eigen::RowMajor>>& jacobian) const;

  const FrameContext& context_;
  const PhotometricOptions& options_;
  const Bounds bounds_;
  const double s2_;
  PhotometricParameters x_{};
  std::vector<PixelData> pixels_;
  std::optional<PixelModel> model_;  // over pixels_, evaluated at x_
  std::vector<double> weights_;
  double robust_cost_ = 0;
  double residual_sd_ = 0;
  int iterations_ = 0;
};

// Cauchy weights from the model's residuals at x_; with cost, also the
// robust cost (only the solution's is reported: a log per pixel).
void IrlsSolve::reweight(bool cost) {
  const std::vector<double>& r = model_->residuals();
  weights_.resize(r.size());
  robust_cost_ = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    weights_[i] = 1 / (1 + r[i] * r[i] / s2_);
    if (cost) robust_cost_ += 0.5 * s2_ * std::log1p(r[i] * r[i] / s2_);
  }
}

bool IrlsSolve::round(std::vector<PixelData> pixels, int max_iterations) {
  model_.reset();
  pixels_ = std::move(pixels);
  model_.emplace(context_, pixels_);
  model_->evaluate(x_);
  reweight(false);
  return levenberg_marquardt(*model_, weights_, bounds_, max_iterations, x_,
                             &iterations_);
}

void IrlsSolve::finish() {
  reweight(true);
  std::vector<double> abs_residuals(model_->residuals());
  for (double& r : abs_residuals) r = std::abs(r);
  residual_sd_ = 1.4826 * median(abs_residuals);
}

// The residuals of real images are not independent pixel by pixel: a model
// error (an edge a little off in print, a tone or blur the model does not
// have, JPEG blocks, demosaicing) is shared along a cell edge. The score
// (weighted residual times Jacobian row) is summed per edge line of the
// template, the nearer of x = k and y = k, and the lines taken as the
// independent pieces of evidence: the meat of a cluster-robust sandwich.
Eigen::MatrixXd IrlsSolve::clustered_score_covariance(
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kP,
                                         Eigen::RowMajor>>& jacobian) const {
  constexpr int kLines = 64;  // per direction, more than any family's width
  std::vector<Vector13> scores(2 * kLines, Vector13::Zero());
  std::vector<bool> used(2 * kLines, false);
  double h[9];
  pose_homography(context_, x_.data() + kOmega, x_.data() + kDt, h);
  const std::vector<double>& residuals = model_->residuals();
  for (size_t i = 0; i < pixels_.size(); ++i) {
    double xc, yc;
    tag_plane_point(h, pixels_[i].u, pixels_[i].v, &xc, &yc);
    const long lx = std::lround(xc), ly = std::lround(yc);
    const int line =
        std::abs(xc - lx) < std::abs(yc - ly)
            ? static_cast<int>(std::clamp(lx, 0L, kLines - 1L))
            : kLines + static_cast<int>(std::clamp(ly, 0L, kLines - 1L));
    scores[line] += weights_[i] * residuals[i] *
                    jacobian.row(static_cast<Eigen::Index>(i)).transpose();
    used[line] = true;
  }
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(kP, kP);
  int clusters = 0;
  for (int line = 0; line < 2 * kLines; ++line) {
    if (!used[line]) continue;
    meat += scores[line] * scores[line].transpose();
    ++clusters;
  }
  if (clusters > 1) meat *= clusters / (clusters - 1.0);
  return meat;
}

// Covariance of all 13 parameters at the solution, the pose block: the
// model-based s^2 H^-1 (H the weighted information, s the robust residual
// sd) and the line-clustered sandwich H^-1 M H^-1, both times
// model_error_scale (the model-error factor squared at this pixel count).
std::optional<IrlsSolve::PoseCovariance> IrlsSolve::pose_covariance() const {
  const auto n_pixels = static_cast<Eigen::Index>(pixels_.size());
  const Eigen::Map<
      const Eigen::Matrix<double, Eigen::Dynamic, kP, Eigen::RowMajor>>
      jacobian(model_->rows().data(), n_pixels, kP);
  // Dynamic size: Eigen's condition estimate warns at fixed size 13.
  const Eigen::MatrixXd full_information =
      model_->normal_equations(weights_).information;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(full_information);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-14) {
    return std::nullopt;
  }
  const Eigen::MatrixXd inverse = ldlt.solve(Eigen::MatrixXd::Identity(kP, kP));
  const Eigen::MatrixXd sandwich =
      inverse * clustered_score_covariance(jacobian) * inverse;
  const double k2 = model_error_scale(options_, pixels_.size());
  const double s2 = residual_sd_ * residual_sd_;
  PoseCovariance out;
  out.model = k2 * s2 * inverse.topLeftCorner<6, 6>();
  // The sandwich's size relative to the model's, averaged over the pose's
  // directions: tr(A^-1 B) / 6.
  const Eigen::Matrix<double, 6, 6> pose_sandwich =
      k2 * sandwich.topLeftCorner<6, 6>();
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> model_ldlt(out.model);
  if (model_ldlt.info() != Eigen::Success) return std::nullopt;
  out.inflation = model_ldlt.solve(pose_sandwich).trace() / 6;
  if (!(out.inflation > 0) || !std::isfinite(out.inflation)) {
    return std::nullopt;
  }
  return out;
}

// The pixel at image row cy + rho is read rho line delays after the row
// through the principal point, when the tag has moved by rho s: it shows
// the template at ray - rho s (a uniform shift: ray - s). The solution's
// first-order change with s is -H^-1 J^T W dr/ds (the normal equations
// differentiated), of which the pose rows are kept.
Eigen::Matrix<double, 6, 4> IrlsSolve::shear_sensitivity(double fy) const {
  const std::vector<Eigen::Vector2d> ray = model_->ray_gradients(x_);
  const std::vector<double>& rows = model_->rows();
  Eigen::Matrix<double, kP, 4> cross = Eigen::Matrix<double, kP, 4>::Zero();
  for (size_t i = 0; i < pixels_.size(); ++i) {
    const double rho = fy * pixels_[i].v;  // rows from the principal point
    const Eigen::Map<const Vector13> j(rows.data() + kP * i);
    const Vector13 wj = weights_[i] * j;
    cross.leftCols<2>() += wj * (-rho * ray[i]).transpose();
    cross.rightCols<2>() += wj * (-ray[i]).transpose();
  }
  const Matrix13 information = model_->normal_equations(weights_).information;
  const Eigen::Matrix<double, kP, 4> d =
      -Eigen::MatrixXd(information).ldlt().solve(Eigen::MatrixXd(cross));
  return d.topRows<6>();
}

}  // namespace

bool StartNeighbourhood::contains(const TagPose& start,
                                  const TagPose& pose) const {
  return rotation_angle(pose.rotation, start.rotation) < rotation_rad &&
         (pose.translation - start.translation).norm() < translation_m;
}

PhotometricRefiner::PhotometricRefiner(const CameraModel& camera,
                                       TagTemplate tag, double size_m,
                                       const PhotometricOptions& options)
    : camera_(camera),
      tag_(std::move(tag)),
      size_m_(size_m),
      options_(options),
      rays_(camera),
      cells_(cell_neighbourhoods(tag_)) {}

PhotometricResult PhotometricRefiner::refine(
    const cv::Mat1b& image, const TagPose& init, std::optional<int> max_pixels,
    const StartNeighbourhood* neighbourhood,
    const Eigen::Vector2d* shear) const {
  const int budget = max_pixels.value_or(options_.max_pixels);
  PhotometricResult result;
  if (image.cols != camera_.width || image.rows != camera_.height) {
    return result;
  }
  const FrameContext context = make_frame_context(init, tag_, size_m_);
  const double cell_px = camera_.fx() * context.cell_m / init.translation.z();
  if (!(cell_px > 2)) return result;  // too small to say more than corners

  const double band = options_.band_px / cell_px;  // in cells
  const PixelBox box = template_box(camera_, context);
  rays_.prepare(box);
  EdgeSamples samples =
      scan_edges({image, rays_, cells_, context}, box, band,
                 scan_stride(budget, options_.band_px, box, cell_px));
  std::vector<PixelData>& pixels = samples.pixels;
  if (pixels.size() < kMinPixels || samples.black_count < 20 ||
      samples.white_count < 20) {
    return result;
  }
  subsample(pixels, budget);
  // A shear predicted for this frame is modelled about the tag's own centre
  // row, rho_c: the rows from it are read (rho - rho_c) line delays from
  // the centre's, so the pixel shows the template at ray - (rho - rho_c) s.
  // (About the principal row the model would move by rho_c s, pixels for a
  // tag far from it, away from where the start put the edges.)
  Eigen::Vector2d applied = Eigen::Vector2d::Zero();
  double centre_rows = 0;
  if (shear != nullptr && camera_.line_delay_s != 0 && shear->allFinite()) {
    applied = *shear;
    centre_rows = camera_.fy() * init.translation.y() / init.translation.z();
    for (PixelData& p : pixels) {
      const double rho = camera_.fy() * p.v - centre_rows;
      p.u -= applied.x() * rho;
      p.v -= applied.y() * rho;
    }
  }
  const double black_level =
      histogram_median(samples.black, samples.black_count);
  const double white_level =
      histogram_median(samples.white, samples.white_count);
  if (white_level - black_level < 10) return result;  // no contrast

  IrlsSolve solve(context, options_, cell_px);
  solve.start(black_level, white_level, options_.initial_blur_px / cell_px);
  // The first round, from the start pose, only has to bring the pose near
  // the minimum: a quarter of the pixels do that at a quarter of the cost.
  std::vector<PixelData> coarse;
  if (options_.irls_rounds > 1 && pixels.size() >= 4 * kMinPixels) {
    for (const PixelData& p : pixels) {
      if (in_coarse_quarter(p)) coarse.push_back(p);
    }
  }
  int round = 0;
  if (coarse.size() >= kMinPixels) {
    if (!solve.round(std::move(coarse), options_.max_iterations)) {
      return result;
    }
    // Not with a modelled shear, which moves the pose from the start by
    // what only the finished refinement says (tag_candidates.cc).
    if (neighbourhood != nullptr && options_.stop_outside_start &&
        applied.isZero() && clearly_outside(*neighbourhood, solve.x())) {
      result.stopped_outside_start = true;
      return result;
    }
    round = 1;
  }
  for (; round < options_.irls_rounds; ++round) {
    // Later rounds only re-weight: they start at the solution.
    if (!solve.round(pixels, round == 0 ? options_.max_iterations
                                        : options_.max_reweighted_iterations)) {
      return result;
    }
  }
  solve.finish();
  const std::optional<IrlsSolve::PoseCovariance> cov = solve.pose_covariance();
  if (!cov) return result;

  const double* omega = solve.x().data() + kOmega;
  const double* dt = solve.x().data() + kDt;
  const Eigen::Vector3d w(omega[0], omega[1], omega[2]);
  const Eigen::Matrix3d rw =
      w.norm() > 0
          ? Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix()
          : Eigen::Matrix3d::Identity();
  result.pose.rotation = init.rotation * rw;
  result.pose.translation =
      init.translation + Eigen::Vector3d(dt[0], dt[1], dt[2]);
  result.model_covariance = cov->model;
  result.inflation = cov->inflation;
  result.pose_covariance = cov->model * cov->inflation;
  if (camera_.line_delay_s != 0) {
    const Eigen::Matrix<double, 6, 4> g = solve.shear_sensitivity(camera_.fy());
    result.shear.sensitivity = g.leftCols<2>();
    result.shear.applied = applied;
    // The model's shear is about the centre row, not the principal row:
    // what is left to the principal row's time is a shift by rho_c s.
    result.shear.offset = g.rightCols<2>() * (centre_rows * applied);
  }
  result.residual_sd = solve.residual_sd();
  result.blur_px = solve.sigma() * cell_px;
  result.cost = solve.robust_cost() / static_cast<double>(solve.pixel_count());
  result.iterations = solve.iterations();
  result.pixels = static_cast<int>(solve.pixel_count());
  result.ok = result.pose.rotation.allFinite() &&
              result.pose.translation.allFinite() &&
              result.pose_covariance.allFinite();
  return result;
}

}  // namespace pushlab
