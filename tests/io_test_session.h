#pragma once

// Builds small valid sessions on disk for the io tests and runs the real
// pushlab binary on them.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>

#include "pushlab/io/camera_model.h"
#include "pushlab/io/session_manifest.h"
#include "test_support.h"

namespace pushlab::testing {

namespace fs = std::filesystem;

inline fs::path test_dir(const std::string& name) {
  const fs::path dir = pushlab::test::test_tmp() / "io" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr int kFrames = 20;
constexpr double kFps = 10;

inline CameraModel test_camera() {
  CameraModel c;
  c.width = kWidth;
  c.height = kHeight;
  c.camera_matrix = cv::Matx33d(60.5, 0, 31.25, 0, 61.0, 23.75, 0, 0, 1);
  c.distortion = {-0.125, 0.0625, 0.001, -0.002, 0.01};
  return c;
}

inline cv::Mat test_frame(int i) {
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::rectangle(image, cv::Rect(4 + i, 8, 20, 20), cv::Scalar(220, 220, 220),
                cv::FILLED);
  return image;
}

struct SessionOptions {
  bool image_dir = false;  // frames/ instead of video.avi
  bool timestamps = false;
  CameraFileForm camera_form = CameraFileForm::kOpenCv;
};

// Native biotac.csv: 100 Hz over [0, 2.5) s with th, ff PDC and an electrode.
inline std::string native_biotac_text() {
  std::ostringstream s;
  s << "# a BioTac log\nt,th_pdc,ff_pdc,ff_e1\n";
  for (int i = 0; i < 250; ++i) {
    s << i * 0.01 << "," << 2000 + i % 7 << "," << 1800 + i << "," << 3000 - i
      << "\n";
  }
  return s.str();
}

inline SessionManifest test_manifest(const SessionOptions& o) {
  SessionManifest m;
  m.name = "io-test";
  m.experiment = "multi-direction";
  m.manipulation = "yaw";
  m.support_model = "hybrid";
  m.push_finger = "ff";
  m.video.file = o.image_dir ? "frames" : "video.avi";
  if (o.timestamps) m.video.timestamps = "video_timestamps.csv";
  m.video.fps = kFps;
  m.video.start_time = 0.05;
  m.tag.id = 7;
  m.tag.size_m = 0.03;
  m.tag.object_offset_m = {0, 0, 0.02};
  m.timing.baseline_s = {-0.3, 0.0};
  m.timing.samples_s = {0.0, 0.3, 0.6, 1.0};
  m.timing.window_s = {0.0, 1.0};
  return m;
}

// A session over about 2 s: frames at 0.05 + i / 10 s, BioTac at 100 Hz,
// three pushes of which the last is only partly covered.
inline fs::path make_session(const std::string& name,
                             const SessionOptions& o = {}) {
  const fs::path dir = test_dir(name);
  if (o.image_dir) {
    fs::create_directories(dir / "frames");
    for (int i = 0; i < kFrames; ++i) {
      char file[32];
      std::snprintf(file, sizeof file, "frame_%04d.png", i);
      cv::imwrite((dir / "frames" / file).string(), test_frame(i));
    }
  } else {
    cv::VideoWriter writer((dir / "video.avi").string(),
                           cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps,
                           cv::Size(kWidth, kHeight));
    for (int i = 0; i < kFrames; ++i) writer.write(test_frame(i));
  }
  if (o.timestamps) {
    std::ostringstream s;
    s << "frame,t\n";
    for (int i = 0; i < kFrames; ++i) s << i << "," << 0.05 + i * 0.1 << "\n";
    write_text(dir / "video_timestamps.csv", s.str());
  }
  write_camera_model((dir / "camera.yaml").string(), test_camera(),
                     o.camera_form);
  write_text(dir / "biotac.csv", native_biotac_text());
  write_text(dir / "pushes.csv",
             "push_id,t_start,theta_deg,alpha_deg,distance_mm,sequence,note\n"
             "0,0.4,-60,-45,8,0,first\n"
             "1,0.9,-60,-30,8,0,second\n"
             "2,1.5,-45,-45,12,1,late\n");
  write_session_manifest((dir / "session.yaml").string(), test_manifest(o));
  return dir;
}

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline RunResult run_pushlab(const std::string& args) {
  static int counter = 0;
  const fs::path base = pushlab::test::test_tmp() / "io" / "runs";
  fs::create_directories(base);
  const std::string stem = (base / ("run" + std::to_string(::getpid()) + "_" +
                                    std::to_string(counter++)))
                               .string();
  const std::string command = "'" + pushlab::test::pushlab() + "' " + args +
                              " >'" + stem + ".out' 2>'" + stem + ".err'";
  const int status = std::system(command.c_str());
  RunResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  r.out = read_text(stem + ".out");
  r.err = read_text(stem + ".err");
  return r;
}

}  // namespace pushlab::testing
