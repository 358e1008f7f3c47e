#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "pushlab/io/csv_writer.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/push_table.h"
#include "pushlab/stats/angles.h"
#include "pushlab/synth/protocol.h"
#include "pushlab/synth/session_generator.h"
#include "pushlab/synth/timeline.h"
#include "pushlab/synth/truth_features.h"

namespace pushlab {

void generate_table(const SynthOptions& o, OutputDir& out) {
  const Protocol protocol = synth_protocol(o);
  // The same draws as a full session of this seed: the same pushes and the
  // same outcomes, only without signals and video.
  std::mt19937_64 rng(o.seed);
  const Timeline timeline(protocol, o.duration_scale, o.variation, rng);
  std::mt19937_64 measurement_rng(o.seed ^ 0x5DEECE66DULL);
  // spring_pdc's own stream and distribution (which keeps a spare draw): the
  // other columns stay what they were before the column existed.
  std::mt19937_64 spring_rng(o.seed ^ 0x9E3779B97F4A7C15ULL);
  std::normal_distribution<double> spring_normal(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d axis(protocol.expected_axis[0],
                             protocol.expected_axis[1],
                             protocol.expected_axis[2]);
  const std::string session =
      fmt::format("{}-{}-s{}", o.experiment, protocol.manipulation, o.seed);
  const bool has_spring = !protocol.spring_finger.empty();

  std::vector<std::string> header = push_table_columns();
  if (has_spring) header.push_back("spring_pdc");
  header.insert(header.end(), {"repeat", "label"});
  if (has_spring) header.push_back("spring_disp_mm");
  CsvWriter w(header);
  for (const auto& p : timeline.pushes()) {
    const PushOutcome& r = p.outcome;
    // What extraction would measure: the features of the drawn push plus
    // measurement noise of the size extraction reaches (issue 3 targets).
    const double n = o.noise;
    const double pk1 = r.pk1 + 0.2 * n * normal(measurement_rng);
    const double pk2 = r.pk2 + 0.2 * n * normal(measurement_rng);
    const double pk4 = r.pk4 + 0.3 * n * normal(measurement_rng);
    const double b = 1.7 * r.pk1 + 1.8 * r.pk2;
    const double pk3 = (r.pk4 - b) / 3.5 + 0.1 * n * normal(measurement_rng);
    Eigen::Vector3d vr = r.rotation_vector;
    vr += Eigen::Vector3d(0.004 * normal(measurement_rng),
                          0.004 * normal(measurement_rng),
                          0.0005 * normal(measurement_rng)) *
          n;
    const Eigen::Vector3d tb =
        tait_bryan_zyx(rotation_from_vector(vr)) * kDegPerRad;
    const double trans =
        r.translation_mm.norm() + 0.05 * n * normal(measurement_rng);
    w.cell(session)
        .cell(p.push_id)
        .cell(static_cast<long long>(p.plan.sequence))
        .cell(p.plan.theta_deg)
        .cell(p.plan.alpha_deg)
        .cell(p.plan.distance_mm)
        .cell(p.t_start)
        .cell(pk1)
        .cell(pk2)
        .cell(pk3)
        .cell(pk4)
        .cell(vr.x())
        .cell(vr.y())
        .cell(vr.z())
        .cell(vr.norm() * kDegPerRad)
        .cell(vr.dot(axis) * kDegPerRad)
        .cell(tb[0])
        .cell(tb[1])
        .cell(tb[2])
        .cell(std::max(0.0, trans))
        .cell(1.0)
        .cell(1)
        .cell(1)
        .cell(static_cast<long long>(r.slip));
    // The sd columns say the noise drawn above, to first order.
    const Eigen::Vector3d vr_sd = Eigen::Vector3d(0.004, 0.004, 0.0005) * n;
    const Eigen::Vector3d u =
        vr.norm() > 0 ? Eigen::Vector3d(vr.normalized()) : axis;
    w.cell(vr_sd.x()).cell(vr_sd.y()).cell(vr_sd.z());
    w.cell(std::sqrt(u.cwiseProduct(u).dot(vr_sd.cwiseProduct(vr_sd))) *
           kDegPerRad)
        .cell(
            std::sqrt(axis.cwiseProduct(axis).dot(vr_sd.cwiseProduct(vr_sd))) *
            kDegPerRad)
        .cell(0.05 * n);
    // Extract's spring_pdc: the drawn value with ~0.3 counts of PDC noise.
    if (has_spring) {
      w.cell(r.spring_pdc + 0.3 * n * spring_normal(spring_rng));
    }
    w.cell(static_cast<long long>(p.plan.repeat)).cell(p.plan.label);
    if (has_spring) w.cell(std::round(r.spring_disp_mm * 1000) / 1000);
    w.end_row();
  }
  out.write_text("pushes.csv", w.text());
}

}  // namespace pushlab
