// Frames per second of TagRenderer::render for the thesis scene at 640x480
// and 1280x720, on one thread and on all threads.
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <random>
#include <tuple>

#include "pushlab/synth/tag_renderer.h"

namespace {

double fps(const pushlab::TagRenderer& renderer, double focal, int frames) {
  pushlab::TagScene scene;
  scene.object_tag.size_m = 0.04;
  scene.distractors.resize(1);
  scene.distractors[0].id = 3;
  scene.distractors[0].tvec = {0.09, 0.03, 0.27};
  scene.capsules.push_back({{100, 100}, {300, 250}, 25, 0.55});
  pushlab::Photometry ph;
  ph.blur_sigma_px = 0.6;
  ph.noise_sigma = 2;
  std::mt19937_64 rng(1);
  (void)focal;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < frames; ++k) {
    scene.object_tag.rvec = {0.05, -0.03, 0.01 * k};
    scene.object_tag.tvec = {0.0001 * k, 0, 0.24};
    renderer.render(scene, ph, rng);
  }
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return frames / s;
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 60;
  for (const auto& [w, h, f] :
       {std::tuple{640, 480, 600.0}, std::tuple{1280, 720, 900.0}}) {
    pushlab::CameraModel camera;
    camera.width = w;
    camera.height = h;
    camera.camera_matrix =
        cv::Matx33d(f, 0, w / 2.0 - 0.5, 0, f, h / 2.0 - 0.5, 0, 0, 1);
    camera.distortion = {-0.12, 0.05, 0.001, -0.001, 0};
    const pushlab::TagRenderer renderer(camera);
    double one = 0;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      cv::setNumThreads(1);
      one = fps(renderer, f, frames);
    }
    cv::setNumThreads(-1);
    const double all = fps(renderer, f, frames);
    std::printf("%dx%d: %.1f fps on 1 thread, %.1f fps on all threads\n", w, h,
                one, all);
  }
  return 0;
}
