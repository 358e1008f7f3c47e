#include "extract_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "pushlab/features/rotation.h"
#include "pushlab/haptic/haptic_features.h"
#include "pushlab/report/plot.h"
#include "pushlab/report/time_axis.h"
#include "pushlab/stats/angles.h"

namespace pushlab {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

const Color kWindow{120, 120, 120, 0.13};
const Color kBaseline{31, 119, 180, 0.15};

// Yaw/pitch/roll (deg) of reference^T R(t) for every frame, NaN where the
// tag was not found; gaps of the track stay gaps in the lines.
void angle_series(const Track& track, const Eigen::Matrix3d& reference,
                  double t_offset, std::vector<double>& t,
                  std::vector<double> (&angles)[3]) {
  for (const TrackedFrame& f : track.frames) {
    t.push_back(f.t - t_offset);
    Eigen::Vector3d a = Eigen::Vector3d::Constant(kNan);
    if (f.detected) {
      a = tait_bryan_zyx_angles(reference.transpose() * f.rotation) *
          kDegPerRad;
    }
    for (int k = 0; k < 3; ++k) angles[k].push_back(a[k]);
  }
}

// Each sample of `pdc` minus the baseline of the push whose stretch holds it
// (from its baseline window to the next push's), NaN before the first; the
// line breaks where the baseline switches. `baselines` as (t_start, value).
std::vector<double> zeroed_by_push(
    const PdcSignal& pdc, std::vector<std::pair<double, double>> baselines,
    double baseline_from_s) {
  std::vector<double> zeroed(pdc.t.size(), kNan);
  std::sort(baselines.begin(), baselines.end());
  for (size_t i = 0; i < pdc.t.size(); ++i) {
    const double from_next = pdc.t[i] - baseline_from_s;
    auto it = std::upper_bound(baselines.begin(), baselines.end(),
                               std::make_pair(from_next, 1e300));
    if (it != baselines.begin()) zeroed[i] = pdc.pdc[i] - std::prev(it)->second;
  }
  for (const auto& [t_start, baseline] : baselines) {
    const double at = t_start + baseline_from_s;
    const size_t i =
        std::lower_bound(pdc.t.begin(), pdc.t.end(), at) - pdc.t.begin();
    if (i > 0 && i < zeroed.size()) zeroed[i - 1] = kNan;
  }
  return zeroed;
}

// The other fingers of the log, zeroed like the push finger, as thin lines
// in a colour of their own.
void add_other_fingers(Panel& panel, const Session& session,
                       const PdcEnvelope& envelope,
                       const SessionFeatures& features) {
  const SessionManifest& m = session.manifest;
  const std::map<std::string, int> colors{
      {"th", 4}, {"ff", 9}, {"mf", 7}, {"rf", 6}, {"lf", 8}};
  for (const FingerSignal& finger : finger_signals(m, session.biotac)) {
    if (finger.role == "push") continue;
    std::vector<std::pair<double, double>> baselines;
    for (const PushFeatures& p : features.pushes) {
      const FingerFeatures* f = find_finger(p, finger.finger);
      if (f && f->baseline) baselines.push_back({p.push.t_start, *f->baseline});
    }
    const PdcSignal points = envelope.points(finger.finger);
    Series line{
        points.t, zeroed_by_push(points, baselines, m.timing.baseline_s[0]),
        finger.role == "spring" ? finger.finger + " (spring)" : finger.finger,
        palette_color(colors.at(finger.finger))};
    line.width = 0.7;
    panel.series.push_back(std::move(line));
  }
}

std::string push_title(const PushFeatures& p) {
  return fmt::format("push {}: θ = {:g}°, α = {:g}°, P_l = {:g} mm",
                     p.push.push_id, p.push.theta_deg, p.push.alpha_deg,
                     p.push.distance_mm);
}

}  // namespace

void plot_session_signals(const std::string& png_path, const Session& session,
                          const PdcEnvelope& envelope, const Track& track,
                          const SessionFeatures& features) {
  const SessionManifest& m = session.manifest;
  const PdcSignal pdc = envelope.points(m.push_finger);
  std::vector<Span> spans;
  for (const PushFeatures& p : features.pushes) {
    spans.push_back({p.push.t_start + m.timing.window_s[0],
                     p.push.t_start + m.timing.window_s[1], kWindow,
                     "push window"});
  }
  const std::pair<double, double> x_range{session.t_begin, session.t_end};
  const SessionTimeAxis axis = session_time_axis(session.t_begin);

  Figure fig(png_path, 1500, 1000, 3, 1);
  fig.set_title(
      fmt::format("{} — push finger {}{} and object rotation", m.name,
                  m.push_finger,
                  m.spring_finger ? ", spring finger " + *m.spring_finger : ""),
      fmt::format("{} experiment, {} manipulation, {} pushes", m.experiment,
                  m.manipulation, features.pushes.size()));

  Panel raw;
  raw.title = "raw PDC";
  raw.y_label = "PDC (counts)";
  raw.spans = spans;
  raw.series.push_back(
      {pdc.t, pdc.pdc, m.push_finger + " PDC", palette_color(0)});
  raw.x_range = x_range;
  raw.legend = LegendPlace::kOutsideRight;
  raw.show_x_labels = false;
  place_on_time_axis(raw, axis);
  fig.draw(0, raw);

  Panel zero;
  zero.title = "zeroed PDC of every finger (minus each push's baseline)";
  zero.y_label = "ΔPDC (counts)";
  zero.spans = spans;
  std::vector<std::pair<double, double>> baselines;
  for (const PushFeatures& p : features.pushes) {
    if (p.haptic.baseline)
      baselines.push_back({p.push.t_start, *p.haptic.baseline});
  }
  zero.series.push_back({pdc.t,
                         zeroed_by_push(pdc, baselines, m.timing.baseline_s[0]),
                         m.push_finger + " (push)", palette_color(0)});
  add_other_fingers(zero, session, envelope, features);
  Series samples;
  samples.label = "samples p(s_i)";
  samples.color = palette_color(3);
  samples.line = false;
  samples.markers = true;
  samples.marker_scale = 0.7;
  for (const PushFeatures& p : features.pushes) {
    for (int j = 0; j < 4; ++j) {
      if (!p.haptic.p[j]) continue;
      samples.x.push_back(p.push.t_start + m.timing.samples_s[j]);
      samples.y.push_back(*p.haptic.p[j]);
    }
  }
  zero.series.push_back(samples);
  zero.lines.push_back({0.0, false, {0, 0, 0, 0.5}, 2, ""});
  zero.x_range = x_range;
  zero.legend = LegendPlace::kOutsideRight;
  zero.show_x_labels = false;
  place_on_time_axis(zero, axis);
  fig.draw(1, zero);

  // Angles relative to the first tracked pose: the absolute camera-frame
  // angles of a tag facing the camera mean little.
  Eigen::Matrix3d first = Eigen::Matrix3d::Identity();
  for (const TrackedFrame& f : track.frames) {
    if (f.detected) {
      first = f.rotation;
      break;
    }
  }
  std::vector<double> t, a[3];
  angle_series(track, first, 0.0, t, a);
  Panel angles;
  angles.title = "object rotation relative to the first tracked frame";
  angles.x_label = axis.label;
  angles.y_label = "angle (deg)";
  angles.spans = spans;
  const char* names[3] = {"yaw (z)", "pitch (y')", "roll (x'')"};
  for (int k = 0; k < 3; ++k) {
    angles.series.push_back({t, a[k], names[k], palette_color(k + 1)});
  }
  angles.x_range = x_range;
  angles.legend = LegendPlace::kOutsideRight;
  place_on_time_axis(angles, axis);
  fig.draw(2, angles);
  fig.finish();  // a write that fails throws here, not in the destructor
}

void plot_push(const std::string& png_path, const Session& session,
               const Track& track, const PushFeatures& push) {
  const SessionManifest& m = session.manifest;
  const auto& timing = m.timing;
  const double t0 = push.push.t_start;
  const double from = std::min(timing.baseline_s[0], timing.window_s[0]) - 0.2;
  const double to = std::max(timing.samples_s[3], timing.window_s[1]) + 1.2;
  const PdcSignal pdc =
      pdc_signal(session.biotac, m.push_finger, m.biotac.clock_offset_s);

  Figure fig(png_path, 1200, 900, 2, 1);
  std::string flags =
      fmt::format("haptic_ok {}, visual_ok {}, slip {}",
                  push.haptic.haptic_ok ? 1 : 0, push.visual.visual_ok ? 1 : 0,
                  push.slip ? (*push.slip ? "1" : "0") : "unknown");
  fig.set_title(fmt::format("{} — {}", m.name, push_title(push)), flags);

  Panel h;
  h.title = "push-finger PDC minus baseline";
  h.y_label = "ΔPDC (counts)";
  h.x_range = std::make_pair(from, to);
  h.spans.push_back({timing.baseline_s[0], timing.baseline_s[1], kBaseline,
                     "baseline window"});
  h.spans.push_back(
      {timing.window_s[0], timing.window_s[1], kWindow, "push window"});
  Series signal{{}, {}, m.push_finger + " PDC − baseline", palette_color(0)};
  if (push.haptic.baseline) {
    for (size_t i = 0; i < pdc.t.size(); ++i) {
      if (pdc.t[i] < t0 + from || pdc.t[i] > t0 + to) continue;
      // Break the line across gaps in the log.
      if (!signal.x.empty() && pdc.t[i] - t0 - signal.x.back() > 0.1) {
        signal.x.push_back(kNan);
        signal.y.push_back(kNan);
      }
      signal.x.push_back(pdc.t[i] - t0);
      signal.y.push_back(pdc.pdc[i] - *push.haptic.baseline);
    }
  }
  h.series.push_back(signal);
  Series pk{{}, {}, "", palette_color(3)};
  pk.markers = true;
  pk.marker_scale = 0.8;
  pk.width = 2.0;
  for (int j = 0; j < 4; ++j) {
    pk.x.push_back(timing.samples_s[j]);
    pk.y.push_back(push.haptic.p[j].value_or(kNan));
  }
  pk.label = "samples p(s_i)";
  h.series.push_back(pk);
  if (push.haptic.pk4) {
    h.lines.push_back({*push.haptic.pk4, false, palette_color(1), 2, "pk4"});
  }
  h.lines.push_back({0.0, false, {0, 0, 0, 0.4}, 1, ""});
  if (push.haptic.pk1) {
    h.title = fmt::format(
        "push-finger PDC minus baseline: pk1 {:.2f}, pk2 {:.2f}, pk3 {:.2f} "
        "counts/s, pk4 {:.2f} counts",
        *push.haptic.pk1, *push.haptic.pk2, *push.haptic.pk3, *push.haptic.pk4);
  } else {
    h.title = "push-finger PDC minus baseline: haptic features missing";
  }
  h.show_x_labels = false;
  h.legend = LegendPlace::kOutsideRight;
  fig.draw(0, h);

  Panel v;
  v.title = push.visual.visual_ok
                ? fmt::format(
                      "rotation relative to R_ref: |V_r| = {:.3f}°, "
                      "δ = {:.3f}°, trans {:.3f} mm",
                      *push.visual.rot_deg, *push.visual.delta_deg,
                      *push.visual.trans_mm)
                : "rotation relative to R_ref: visual features missing";
  v.x_label = "time since push start t − t_0 (s)";
  v.y_label = "angle (deg)";
  v.x_range = std::make_pair(from, to);
  v.spans = h.spans;
  std::vector<double> t, a[3];
  const Eigen::Matrix3d ref =
      push.visual.visual_ok ? push.visual.r_ref : Eigen::Matrix3d::Identity();
  if (push.visual.visual_ok) angle_series(track, ref, t0, t, a);
  const char* names[3] = {"yaw (z)", "pitch (y')", "roll (x'')"};
  for (int k = 0; k < 3; ++k) {
    Series s{t, a[k], names[k], palette_color(k + 1)};
    s.markers = true;
    s.marker_scale = 0.35;
    v.series.push_back(s);
  }
  if (push.visual.t_star) {
    v.lines.push_back({*push.visual.t_star - t0,
                       true,
                       {0, 0, 0, 0.7},
                       2,
                       "t* (max rotation)"});
  }
  v.lines.push_back({0.0, false, {0, 0, 0, 0.4}, 1, ""});
  v.legend = LegendPlace::kOutsideRight;
  fig.draw(1, v);
  fig.finish();
}

}  // namespace pushlab
