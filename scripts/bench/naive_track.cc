// The straightforward way to track a tag, for scripts/bench-extract:
// cv::VideoCapture::read every frame, convert to grey, full-frame
// libapriltag detection (tag36h11, quad_decimate 2, one thread).
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: naive_track VIDEO\n");
    return 2;
  }
  cv::VideoCapture capture(argv[1], cv::CAP_FFMPEG);
  if (!capture.isOpened()) {
    std::fprintf(stderr, "%s: cannot open\n", argv[1]);
    return 2;
  }
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = 2;
  detector->nthreads = 1;
  cv::Mat frame, grey;
  long frames = 0, detections = 0;
  while (capture.read(frame)) {
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    image_u8_t im{grey.cols, grey.rows, static_cast<int>(grey.step[0]),
                  grey.data};
    zarray_t* found = apriltag_detector_detect(detector, &im);
    detections += zarray_size(found);
    apriltag_detections_destroy(found);
    ++frames;
  }
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  std::printf("%ld frames, %ld detections\n", frames, detections);
  return 0;
}
