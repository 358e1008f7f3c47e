# shellcheck shell=bash
# The generated sessions scripts/bench-extract and scripts/bench-start
# measure, made once by `pushlab synth` (build/ built) and then reused:
#   bench_generate DIR SYNTH-ARGS...   makes DIR unless it holds a session
#   bench_extract_sessions             prints their directories, generating
#                                      any missing.
# The first is the issue-3 bench video (36 pushes, textured background,
# sensor noise, a distractor tag); the plain ones have a plain background,
# no noise and no distractor (they decode ~1.8x faster, so tracking weighs
# more); the 640x480 ones are the thesis's webcam size.
bench_generate() {
  local dir=$1
  shift
  if [[ ! -f "$dir/session.yaml" ]]; then
    echo "bench: generating $dir (once; up to several minutes)" >&2
    rm -rf "$dir"
    build/cli/pushlab synth "$@" -q -o "$dir" >&2
  fi
}

bench_extract_sessions() {
  local plain=(--background plain --noise 0 --no-distractor)
  local recipes=(
    "bench-extract-1280x720|multi-direction --pushes 36 --seed 1 --resolution 1280x720 --fps 30"
    "bench-extract-plain-1280x720|multi-direction --pushes 12 --seed 2 --resolution 1280x720 --fps 30 ${plain[*]}"
    "bench-extract-640x480|multi-direction --pushes 12 --seed 3 --resolution 640x480 --fps 30"
    "bench-extract-plain-640x480|multi-direction --pushes 12 --seed 2 --resolution 640x480 --fps 30 ${plain[*]}"
  )
  local recipe dir
  for recipe in "${recipes[@]}"; do
    dir=datasets/generated/${recipe%%|*}
    # shellcheck disable=SC2086
    bench_generate "$dir" ${recipe#*|}
    echo "$dir"
  done
}
