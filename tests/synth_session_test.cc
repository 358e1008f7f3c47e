// Whole generated sessions, one per experiment type: the tag in the video is
// where truth/poses.csv says it is (libapriltag finds it and its corners
// agree with the projection through camera.yaml), and pushlab reads them.
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "experiment_sessions.h"
#include "pushlab/io/camera_model.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/session_manifest.h"
#include "test_support.h"

namespace pushlab {
namespace {

struct DetectionStats {
  int visible_frames = 0;  // tag in view and not occluded
  int detected = 0;        // of those, found with the object's id
  int wrong_id_as_object = 0;
  std::vector<double> corner_errors_px;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1,
                    static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

DetectionStats detect_session(const std::filesystem::path& dir) {
  const SessionManifest m = read_session_manifest(dir.string());
  const CameraModel camera = read_camera_model((dir / m.camera).string());
  const CsvTable poses = read_csv((dir / "truth" / "poses.csv").string());
  const CsvTable frames = read_csv((dir / "truth" / "frames.csv").string());

  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = 1.0;
  detector->refine_edges = 1;
  detector->nthreads = 1;

  cv::VideoCapture video;
  const bool image_dir = std::filesystem::is_directory(dir / m.video.file);
  std::vector<std::filesystem::path> images;
  if (image_dir) {
    for (const auto& e :
         std::filesystem::directory_iterator(dir / m.video.file))
      images.push_back(e.path());
    std::sort(images.begin(), images.end());
  } else {
    video.open((dir / m.video.file).string(), cv::CAP_FFMPEG);
  }
  DetectionStats stats;
  const double s = m.tag.size_m / 2;
  const Eigen::Vector3d offset(m.tag.object_offset_m[0],
                               m.tag.object_offset_m[1],
                               m.tag.object_offset_m[2]);
  for (size_t i = 0; i < poses.rows.size(); ++i) {
    cv::Mat image;
    if (image_dir) {
      image = cv::imread(images.at(i).string(), cv::IMREAD_GRAYSCALE);
    } else {
      cv::Mat bgr;
      if (!video.read(bgr)) break;
      cv::cvtColor(bgr, image, cv::COLOR_BGR2GRAY);
    }
    const bool visible =
        frames.number(i, frames.require_column("tag_in_view")) == 1 &&
        frames.number(i, frames.require_column("occluded_frac")) == 0;
    image_u8_t im{image.cols, image.rows, static_cast<int>(image.step),
                  image.data};
    zarray_t* detections = apriltag_detector_detect(detector, &im);
    // Truth corners: object pose -> tag centre -> the four corners in det->p
    // order, projected with the session's own calibration.
    const Eigen::Vector3d rv(poses.number(i, 1), poses.number(i, 2),
                             poses.number(i, 3));
    const Eigen::Vector3d p(poses.number(i, 4), poses.number(i, 5),
                            poses.number(i, 6));
    const Eigen::Matrix3d r =
        rv.norm() > 0
            ? Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix()
            : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d centre = p - r * offset;
    std::vector<cv::Point3d> corners3;
    for (auto [x, y] : {std::pair{-s, s}, {s, s}, {s, -s}, {-s, -s}}) {
      const Eigen::Vector3d c = centre + r * Eigen::Vector3d(x, y, 0);
      corners3.emplace_back(c.x(), c.y(), c.z());
    }
    std::vector<cv::Point2d> truth;
    cv::projectPoints(corners3, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                      camera.camera_matrix, camera.distortion, truth);
    bool found = false;
    for (int d = 0; d < zarray_size(detections); ++d) {
      apriltag_detection_t* det;
      zarray_get(detections, d, &det);
      if (det->id != m.tag.id) continue;
      // libapriltag's pixel centres are at +0.5.
      double worst = 0;
      for (int c = 0; c < 4; ++c) {
        worst = std::max(worst, std::hypot(det->p[c][0] - 0.5 - truth[c].x,
                                           det->p[c][1] - 0.5 - truth[c].y));
      }
      if (worst > 10) {
        ++stats.wrong_id_as_object;
        continue;
      }
      found = true;
      if (visible) {
        for (int c = 0; c < 4; ++c) {
          stats.corner_errors_px.push_back(
              std::hypot(det->p[c][0] - 0.5 - truth[c].x,
                         det->p[c][1] - 0.5 - truth[c].y));
        }
      }
    }
    apriltag_detections_destroy(detections);
    if (visible) {
      ++stats.visible_frames;
      stats.detected += found;
    }
  }
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  return stats;
}

// libapriltag finds the object's tag where it is unoccluded, at the corners
// truth projects.
void expect_detected_where_truth_projects(const std::filesystem::path& dir,
                                          const std::string& name) {
  const DetectionStats stats = detect_session(dir);
  ASSERT_GT(stats.visible_frames, 100);
  const double rate =
      static_cast<double>(stats.detected) / stats.visible_frames;
  const double p50 = percentile(stats.corner_errors_px, 0.5);
  const double p95 = percentile(stats.corner_errors_px, 0.95);
  ::testing::Test::RecordProperty("detection_rate", std::to_string(rate));
  ::testing::Test::RecordProperty("corner_p95_px", std::to_string(p95));
  std::printf(
      "%s: %d visible frames, detected %.1f %%, corners p50 %.3f px, "
      "p95 %.3f px\n",
      name.c_str(), stats.visible_frames, 100 * rate, p50, p95);
  EXPECT_GE(rate, 0.95);
  EXPECT_LE(p95, 0.5);
  EXPECT_EQ(stats.wrong_id_as_object, 0);
}

class EveryExperiment : public ::testing::TestWithParam<test::SessionCase> {};

TEST_P(EveryExperiment, TagIsDetectedWhereTruthProjectsIt) {
  const test::SessionCase& c = GetParam();
  expect_detected_where_truth_projects(test::experiment_session(c),
                                       c.experiment);
}

// The same at 1280x720 (short action pairs: detection needs no timing).
TEST(Synth, TagIsDetectedWhereTruthProjectsItAt1280x720) {
  expect_detected_where_truth_projects(
      test::generated_session("detect-720p",
                              "other --resolution 1280x720 --pushes 3 "
                              "--duration-scale 0.2 --fps 10 --occlusion 3 "
                              "--seed 100"),
      "other 1280x720");
}

INSTANTIATE_TEST_SUITE_P(Synth, EveryExperiment,
                         ::testing::ValuesIn(test::every_experiment()),
                         [](const auto& info) {
                           return test::case_name(info.param);
                         });

// Every form a generated session can take is a session pushlab reads.
TEST(SynthForms, PushlabInfoReadsEveryForm) {
  struct Form {
    std::string name, args, expect;
  };
  const std::vector<Form> forms{
      {"ros", "--camera-form ros --biotac-form ros", "ROS"},
      {"frames", "--video frames --timestamps irregular",
       "video_timestamps.csv"},
      {"avi", "--video avi --clock-offset 0.25", "video.avi"},
  };
  for (const Form& f : forms) {
    const auto dir = test::generated_session(
        "forms-" + f.name,
        "hybrid-direction --pushes 3 --duration-scale 0.2 "
        "--fps 10 --resolution 320x240 --seed 5 " +
            f.args);
    const test::RunResult r =
        test::run(test::pushlab() + " info " + dir.string());
    EXPECT_EQ(r.exit_code, 0) << f.name << ": " << r.output;
    EXPECT_NE(r.output.find("3 pushes"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(f.expect), std::string::npos) << r.output;
  }
}

// The same seed and options give the same bytes.
TEST(SynthForms, GenerationIsDeterministic) {
  const std::string args =
      "robustness --pushes 2 --duration-scale 0.2 --fps 10 --resolution "
      "320x240 "
      "--seed 9 -q -o ";
  const auto a = test::fresh_dir("determinism-a"),
             b = test::fresh_dir("determinism-b");
  ASSERT_EQ(
      test::run(test::pushlab() + " synth " + args + a.string()).exit_code, 0);
  ASSERT_EQ(
      test::run(test::pushlab() + " synth " + args + b.string()).exit_code, 0);
  for (const char* f :
       {"session.yaml", "camera.yaml", "biotac.csv", "pushes.csv", "video.mp4",
        "truth/poses.csv", "truth/pushes.csv"}) {
    EXPECT_TRUE(test::read_text(a / f) == test::read_text(b / f)) << f;
    EXPECT_FALSE(test::read_text(a / f).empty()) << f;
  }
}

}  // namespace
}  // namespace pushlab
