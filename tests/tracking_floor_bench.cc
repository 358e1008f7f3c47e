// Not a test: the CPU extract's tracking takes with and without the
// photometric refinement, for scripts/bench-extract (issue 21). track_video
// runs in this process as extract runs it (all cores, the same options),
// once with the refinement and once without: without it, a frame still
// costs its decoding, its libapriltag detection and planar poses, the
// pipeline and the smoothing, which bounds from below what any refinement,
// however fast, could bring extract's CPU down to. Prints one line,
// "<frames> <ms per frame refined> <ms per frame not refined>".
#include <fmt/format.h>
#include <sys/resource.h>

#include <cstdio>
#include <string>

#include "pushlab/io/input_error.h"
#include "pushlab/io/session.h"
#include "pushlab/track/tracker.h"

namespace pushlab {
namespace {

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec +
                                    usage.ru_stime.tv_usec);
}

// CPU per frame, in ms, of one track_video of the session.
double tracking_ms_per_frame(const Session& session, bool refine,
                             long* frames) {
  TrackOptions options;
  options.refine = refine;
  const double before = process_cpu_seconds();
  const Track track = track_video(session, options);
  const double cpu = process_cpu_seconds() - before;
  *frames = track.frames_read;
  return track.frames_read > 0
             ? 1e3 * cpu / static_cast<double>(track.frames_read)
             : 0;
}

int run(const std::string& dir) {
  SessionOpenOptions open;
  open.scan_video = false;
  const Session session = open_session(dir, open);
  long frames = 0, frames_unrefined = 0;
  const double unrefined =
      tracking_ms_per_frame(session, false, &frames_unrefined);
  const double refined = tracking_ms_per_frame(session, true, &frames);
  if (frames == 0 || frames != frames_unrefined) {
    std::fprintf(stderr, "tracking_floor_bench: %s: %ld and %ld frames read\n",
                 dir.c_str(), frames, frames_unrefined);
    return 1;
  }
  fmt::print("{} {:.4f} {:.4f}\n", frames, refined, unrefined);
  return 0;
}

}  // namespace
}  // namespace pushlab

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tracking_floor_bench <session dir>\n");
    return 2;
  }
  try {
    return pushlab::run(argv[1]);
  } catch (const pushlab::InputError& e) {
    std::fprintf(stderr, "tracking_floor_bench: %s\n", e.what());
    return 2;
  }
}
