// session.yaml reader and writer (docs/session-format.md, "session.yaml").

#include <gtest/gtest.h>

#include <cmath>

#include "io_test_session.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {
namespace {

using testing::test_dir;
using testing::write_text;

std::string manifest_error(const std::string& name, const std::string& yaml) {
  const auto dir = test_dir(name);
  write_text(dir / "session.yaml", yaml);
  try {
    read_session_manifest(dir.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

const char* kMinimal =
    "pushlab_session: 1\nexperiment: density\nmanipulation: pitch\n"
    "push_finger: th\nvideo:\n  file: v.mp4\ntag:\n  id: 3\n  size_m: 0.02\n";

TEST(IoManifest, MinimalManifestGetsDocumentedDefaults) {
  const auto dir = test_dir("manifest-minimal");
  write_text(dir / "session.yaml", kMinimal);
  const SessionManifest m = read_session_manifest(dir.string());
  EXPECT_EQ(m.name, "manifest-minimal");
  EXPECT_EQ(m.experiment, "density");
  EXPECT_EQ(m.manipulation, "pitch");
  EXPECT_EQ(m.support_model, "single");
  EXPECT_EQ(m.push_finger, "th");
  EXPECT_EQ(m.video.file, "v.mp4");
  EXPECT_FALSE(m.video.timestamps.has_value());
  EXPECT_EQ(m.video.fps, 30);
  EXPECT_EQ(m.tag.id, 3);
  EXPECT_EQ(m.tag.size_m, 0.02);
  EXPECT_EQ(m.tag.family, "tag36h11");
  EXPECT_EQ(m.biotac.fingers,
            (std::vector<std::string>{"ff", "mf", "rf", "lf", "th"}));
  EXPECT_EQ(m.timing.samples_s[2], 3.5);
  EXPECT_EQ(m.camera, "camera.yaml");
  EXPECT_FALSE(m.spring_finger.has_value());
  EXPECT_FALSE(m.group.has_value());
  EXPECT_TRUE(m.notes_yaml.empty());
}

TEST(IoManifest, SpringFingerAndGroupAreReadAndLeftOutWhenUnset) {
  const auto dir = test_dir("manifest-spring-group");
  write_text(dir / "session.yaml",
             std::string(kMinimal) + "spring_finger: rf\ngroup: box-a-day-3\n");
  const SessionManifest m = read_session_manifest(dir.string());
  EXPECT_EQ(m.spring_finger, std::optional<std::string>("rf"));
  EXPECT_EQ(m.group, std::optional<std::string>("box-a-day-3"));
  // Unset, the writer leaves both keys out (an absent key means none).
  SessionManifest none = m;
  none.spring_finger.reset();
  none.group.reset();
  write_session_manifest((dir / "session.yaml").string(), none);
  const std::string text = testing::read_text(dir / "session.yaml");
  EXPECT_EQ(text.find("\nspring_finger:"), std::string::npos) << text;
  EXPECT_EQ(text.find("\ngroup:"), std::string::npos) << text;
  const SessionManifest r = read_session_manifest(dir.string());
  EXPECT_FALSE(r.spring_finger.has_value());
  EXPECT_FALSE(r.group.has_value());
}

TEST(IoManifest, WriterRoundTripsEveryField) {
  testing::SessionOptions o;
  o.timestamps = true;
  SessionManifest m = testing::test_manifest(o);
  m.expected_axis = {0.6, 0.0, -0.8};
  m.tag.family = "tagStandard41h12";
  m.tag.size_m = 0.1 + 0.2;  // needs 17 digits
  m.biotac.clock_offset_s = -1.0 / 3.0;
  m.biotac.fingers = {"th", "ff"};
  m.video.start_time = 1e-7;
  m.notes_yaml = "operator: ana\nruns: [1, 2]";
  m.spring_finger = "rf";
  m.group = "box a: day 3";  // needs quoting
  const auto dir = test_dir("manifest-roundtrip");
  write_session_manifest((dir / "session.yaml").string(), m);
  const std::string first = testing::read_text(dir / "session.yaml");
  const SessionManifest r = read_session_manifest(dir.string());
  EXPECT_EQ(r.name, m.name);
  EXPECT_EQ(r.experiment, m.experiment);
  EXPECT_EQ(r.manipulation, m.manipulation);
  EXPECT_EQ(r.support_model, m.support_model);
  EXPECT_EQ(r.push_finger, m.push_finger);
  EXPECT_EQ(r.spring_finger, m.spring_finger);
  EXPECT_EQ(r.group, m.group);
  EXPECT_EQ(r.expected_axis, m.expected_axis);
  EXPECT_EQ(r.camera, m.camera);
  EXPECT_EQ(r.video.file, m.video.file);
  EXPECT_EQ(r.video.timestamps, m.video.timestamps);
  EXPECT_EQ(r.video.fps, m.video.fps);
  EXPECT_EQ(r.video.start_time, m.video.start_time);
  EXPECT_EQ(r.tag.family, m.tag.family);
  EXPECT_EQ(r.tag.id, m.tag.id);
  EXPECT_EQ(r.tag.size_m, m.tag.size_m);
  EXPECT_EQ(r.tag.object_offset_m, m.tag.object_offset_m);
  EXPECT_EQ(r.biotac.file, m.biotac.file);
  EXPECT_EQ(r.biotac.clock_offset_s, m.biotac.clock_offset_s);
  EXPECT_EQ(r.biotac.fingers, m.biotac.fingers);
  EXPECT_EQ(r.pushes, m.pushes);
  EXPECT_EQ(r.timing.baseline_s, m.timing.baseline_s);
  EXPECT_EQ(r.timing.samples_s, m.timing.samples_s);
  EXPECT_EQ(r.timing.window_s, m.timing.window_s);
  EXPECT_NE(r.notes_yaml.find("operator: ana"), std::string::npos);
  // Writing what was read gives the same bytes.
  write_session_manifest((dir / "session.yaml").string(), r);
  EXPECT_EQ(testing::read_text(dir / "session.yaml"), first);
}

TEST(IoManifest, BagStreamsRoundTrip) {
  SessionManifest m = testing::test_manifest(testing::SessionOptions{});
  m.bag = SessionManifest::Bag{"run 3.bag", "receive"};
  m.camera_topic = "/camera/camera_info";
  m.video.topic = "/camera/image_raw";
  m.biotac.topic = "/rh/tactile";
  m.pushes_topic = "/pushlab/push";
  const auto dir = test_dir("manifest-bag");
  write_session_manifest((dir / "session.yaml").string(), m);
  const SessionManifest r = read_session_manifest(dir.string());
  ASSERT_TRUE(r.bag);
  EXPECT_EQ(r.bag->file, "run 3.bag");
  EXPECT_EQ(r.bag->time, "receive");
  EXPECT_EQ(r.camera_topic, m.camera_topic);
  EXPECT_EQ(r.video.topic, m.video.topic);
  EXPECT_EQ(r.biotac.topic, m.biotac.topic);
  EXPECT_EQ(r.pushes_topic, m.pushes_topic);
  // A bag with files for every stream is allowed: the topics are optional.
  write_text(dir / "session.yaml", std::string(kMinimal) + "bag: r.bag\n");
  const SessionManifest files = read_session_manifest(dir.string());
  EXPECT_EQ(files.bag->time, "header");
  EXPECT_FALSE(files.video.topic);
  EXPECT_EQ(files.video.file, "v.mp4");
}

TEST(IoManifest, NotesAreFreeFormAndAxisIsNormalised) {
  const auto dir = test_dir("manifest-notes");
  write_text(dir / "session.yaml",
             std::string(kMinimal) +
                 "expected_axis: [0, 0.002, -1.004]\n"
                 "notes:\n  anything: {goes: here}\n  typo_ok: 1\n");
  const SessionManifest m = read_session_manifest(dir.string());
  EXPECT_NEAR(m.expected_axis[2], -1.0, 1e-5);
  EXPECT_NEAR(std::hypot(m.expected_axis[1], m.expected_axis[2]), 1.0, 1e-12);
  EXPECT_NE(m.notes_yaml.find("typo_ok"), std::string::npos);
}

TEST(IoManifest, RejectsBadValuesNamingTheKey) {
  const std::string base = kMinimal;
  struct Case {
    std::string yaml;
    std::string expect;
  } cases[] = {
      {base + "tag_family: x\n", "key 'tag_family': unknown key"},
      {"pushlab_session: 1\nexperiment: density\nmanipulation: pitch\n"
       "push_finger: th\nvideo:\n  file: v.mp4\n  fsp: 30\ntag:\n  id: 3\n"
       "  size_m: 0.02\n",
       "key 'video.fsp': unknown key (allowed here: file, timestamps, fps, "
       "start_time, topic) (line 7)"},
      {"pushlab_session: 2\nexperiment: density\nmanipulation: pitch\n"
       "push_finger: th\nvideo:\n  file: v.mp4\ntag:\n  id: 3\n  size_m: "
       "0.02\n",
       "key 'pushlab_session': expected format version 1, got 2"},
      {"pushlab_session: 1\nexperiment: density\nmanipulation: pitch\n"
       "push_finger: th\nvideo:\n  file: v.mp4\ntag:\n  id: 3\n  size_m: -1\n",
       "key 'tag.size_m': expected a positive number, got '-1' (line 9)"},
      {"pushlab_session: 1\nexperiment: density\nmanipulation: roll\n"
       "push_finger: th\nvideo:\n  file: v.mp4\ntag:\n  id: 3\n  size_m: 1\n",
       "key 'manipulation': expected one of yaw | pitch, got 'roll'"},
      {"pushlab_session: 1\nexperiment: density\nmanipulation: yaw\n"
       "push_finger: xx\nvideo:\n  file: v.mp4\ntag:\n  id: 3\n  size_m: 1\n",
       "key 'push_finger': expected one of th | ff | mf | rf | lf, got 'xx'"},
      {"experiment: density\nmanipulation: yaw\npush_finger: ff\n"
       "video:\n  file: v.mp4\ntag:\n  id: 3\n  size_m: 1\n",
       "key 'pushlab_session': required key is missing"},
      {base + "expected_axis: [0, 0, -2]\n",
       "key 'expected_axis': expected a unit vector, got length 2"},
      {base + "video_fps: .nan\n", "key 'video_fps': unknown key"},
      {base + "biotac:\n  fingers: [ff, ff]\n",
       "key 'biotac.fingers[1]': finger 'ff' listed twice"},
      {base + "timing:\n  samples_s: [0, 2, 1, 3]\n",
       "key 'timing.samples_s': expected strictly increasing values"},
      {base + "spring_finger: xx\n",
       "key 'spring_finger': expected one of th | ff | mf | rf | lf, got "
       "'xx' (line 10)"},
      {base + "spring_finger: th\n",
       "key 'spring_finger': expected a finger other than push_finger, got "
       "'th' for both (line 10)"},
      {base + "spring_finger:\n",
       "key 'spring_finger': expected one of th | ff | mf | rf | lf, got "
       "nothing"},
      {base + "spring_finger: [rf]\n",
       "key 'spring_finger': expected one of th | ff | mf | rf | lf, got a "
       "list"},
      {base + "group: ''\n",
       "key 'group': expected a non-empty string, got '' (line 10)"},
      {base + "group: {a: 1}\n",
       "key 'group': expected a non-empty string, got a mapping"},
      {base + "group:\n",
       "key 'group': expected a non-empty string, got "
       "nothing"},
      {base + "biotac:\n  topic: /rh/tactile\n",
       "key 'biotac.topic': '/rh/tactile' is a topic of a bag, but "
       "session.yaml names no bag; expected `bag: FILE.bag`"},
      {base + "camera: {topic: /cam/info, extra: 1}\n",
       "key 'camera.extra': unknown key (allowed here: topic)"},
      {base + "bag:\n  file: r.bag\n  time: stamp\n",
       "key 'bag.time': expected one of header | receive, got 'stamp'"},
      {base + "bag: r.bag\nbiotac:\n  file: b.csv\n  topic: /rh/tactile\n",
       "key 'biotac.topic': expected biotac.file or biotac.topic, not both"},
      {"pushlab_session: 1\nexperiment: density\nmanipulation: pitch\n"
       "push_finger: th\nbag: r.bag\nvideo:\n  topic: /cam/image\n"
       "  fps: 30\ntag:\n  id: 3\n  size_m: 1\n",
       "key 'video.fps': not allowed with video.topic: the bag's messages "
       "give the frames and their times"},
      {"pushlab_session: 1\nexperiment: density: x\n",
       "session.yaml:2: YAML syntax error: illegal map value"},
      {"pushlab_session: 1\nexperiment: [density\n",
       "session.yaml:3: YAML syntax error: end of sequence flow not found"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string msg =
        manifest_error("manifest-bad-" + std::to_string(i++), c.yaml);
    EXPECT_NE(msg.find(c.expect), std::string::npos)
        << "got: " << msg << "\nexpected: " << c.expect;
    EXPECT_NE(msg.find("session.yaml"), std::string::npos) << msg;
  }
}

TEST(IoManifest, MissingDirectoryAndFileAreClearErrors) {
  EXPECT_THROW(read_session_manifest("/nonexistent/pushlab/dir"), InputError);
  const auto dir = test_dir("manifest-none");
  try {
    read_session_manifest(dir.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("session.yaml: missing"),
              std::string::npos)
        << e.what();
  }
  // A bag given where a session directory belongs says what to do with it.
  const auto bag = dir / "recording.bag";
  write_text(bag, "#ROSBAG V2.0\n");
  try {
    read_session_manifest(bag.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("recording.bag: a ROS bag, not a "
                                         "session directory"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("pushlab import BAG -o DIR"),
              std::string::npos);
  }
  // import's TODO line is named when its key is missing.
  write_text(dir / "session.yaml",
             "pushlab_session: 1\n# experiment: TODO (one of ...)\n");
  try {
    read_session_manifest(dir.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'experiment': required key is "
                                         "missing: uncomment the `# "
                                         "experiment: TODO` line"),
              std::string::npos)
        << e.what();
  }
}

// tag.bundle (docs/session-format.md, "Tag bundles"): apriltag_ros's layout.
const char* kBundleHead =
    "pushlab_session: 1\nexperiment: density\nmanipulation: pitch\n"
    "push_finger: th\nvideo:\n  file: v.mp4\ntag:\n  family: tag36h11\n"
    "  object_offset_m: [0, 0, 0.01]\n  bundle:\n";

TEST(IoManifest, BundleLayoutIsReadWithDefaultsAndNormalised) {
  const auto dir = test_dir("manifest-bundle");
  write_text(dir / "session.yaml",
             std::string(kBundleHead) +
                 "    - {id: 4, size: 0.02}\n"
                 "    - {id: 9, size: 0.03, x: 0.05, y: -0.01, z: 0.002, "
                 "qw: 0.7072, qx: 0, qy: 0, qz: 0.7072}\n");
  const SessionManifest m = read_session_manifest(dir.string());
  ASSERT_EQ(m.tag.bundle.size(), 2u);
  EXPECT_EQ(m.tag.bundle[0].id, 4);
  EXPECT_EQ(m.tag.bundle[0].size_m, 0.02);
  EXPECT_EQ(m.tag.bundle[0].position_m, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(m.tag.bundle[0].quaternion, (std::array<double, 4>{1, 0, 0, 0}));
  EXPECT_EQ(m.tag.bundle[1].id, 9);
  EXPECT_EQ(m.tag.bundle[1].position_m[0], 0.05);
  EXPECT_EQ(m.tag.bundle[1].position_m[1], -0.01);
  // |q| = 0.7072 sqrt 2 = 1.000132: within 1e-3, normalised to 1/sqrt 2.
  EXPECT_NEAR(m.tag.bundle[1].quaternion[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(m.tag.bundle[1].quaternion[3], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(m.tag.object_offset_m[2], 0.01);
  // Writing and reading again keeps the layout, without id and size_m.
  write_session_manifest((dir / "session.yaml").string(), m);
  const std::string text = testing::read_text(dir / "session.yaml");
  EXPECT_EQ(text.find("size_m"), std::string::npos) << text;
  const SessionManifest r = read_session_manifest(dir.string());
  ASSERT_EQ(r.tag.bundle.size(), 2u);
  EXPECT_EQ(r.tag.bundle[1].quaternion, m.tag.bundle[1].quaternion);
  EXPECT_EQ(r.tag.bundle[1].position_m, m.tag.bundle[1].position_m);
  EXPECT_EQ(r.tag.bundle[1].size_m, 0.03);
}

TEST(IoManifest, BundleErrorsNameTheEntryAndKey) {
  const std::string head = kBundleHead;
  const std::string ok = "    - {id: 1, size: 0.02}\n";
  struct Case {
    std::string yaml;
    std::string expect;
  } cases[] = {
      {head + ok + "    - {id: 2, size: 0.02}\n    - {id: 1, size: 0.03}\n",
       "key 'tag.bundle[2].id': duplicate id 1 in the bundle"},
      {head + ok + "    - {id: 2, size: 0.02, qw: 0.9}\n",
       "key 'tag.bundle[1].qw': expected a unit quaternion (qw qx qy qz), got "
       "norm 0.9"},
      {head + ok + "    - {id: 2, size: 0.02, qx: 0.5}\n",
       "key 'tag.bundle[1].qx': expected a unit quaternion"},
      {head + ok + "    - {id: 2, size: 0}\n",
       "key 'tag.bundle[1].size': expected a positive number, got '0'"},
      {head + ok + "    - {id: 2, size: -0.01}\n",
       "key 'tag.bundle[1].size': expected a positive number"},
      {head + ok + "    - {id: 2, size_m: 0.02}\n",
       "key 'tag.bundle[1].size_m': unknown key (allowed here: id, size, x, "
       "y, z, qw, qx, qy, qz)"},
      {head + ok + "    - {id: 2}\n",
       "key 'tag.bundle[1].size': required key is missing"},
      {head + "    - {id: -1, size: 0.02}\n",
       "key 'tag.bundle[0].id': expected a non-negative integer"},
      {head + "    []\n", "key 'tag.bundle': expected a non-empty list"},
      {std::string(kBundleHead)
               .replace(std::string(kBundleHead).find("  bundle:"), 0,
                        "  id: 3\n") +
           ok,
       "key 'tag.id': not allowed with tag.bundle"},
      {head + "    - {id: 1, size: 0.02, x: .nan}\n",
       "key 'tag.bundle[0].x': expected a finite number"},
  };
  for (const Case& c : cases) {
    const std::string message = manifest_error("manifest-bundle-bad", c.yaml);
    EXPECT_NE(message.find("session.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expect), std::string::npos)
        << "yaml:\n"
        << c.yaml << "\nmessage: " << message;
  }
}

}  // namespace
}  // namespace pushlab
