// The first frames of a video file (lib/io/video_source.cc: libav straight
// to luma, else OpenCV's FFmpeg backend); libav tells the container by its
// bytes, so MJPEG AVI, H.264 MP4, PNG and JPEG all come in through here.
#include "fuzz_target.h"
#include "pushlab/io/session_manifest.h"
#include "pushlab/io/video_source.h"

PUSHLAB_FUZZ_TARGET(video_frame) {
  pushlab::fuzz::write_fuzz_file("video", bytes);
  pushlab::SessionManifest manifest;
  manifest.video.file = "video";
  pushlab::VideoSource source(pushlab::fuzz::fuzz_dir(), manifest);
  pushlab::Frame frame;
  for (int i = 0; i < 2 && source.read(frame); ++i) {
  }
}
