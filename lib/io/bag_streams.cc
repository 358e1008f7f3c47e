// The camera calibration, BioTac log and push log of a session, read from
// a bag's topics (docs/session-format.md, "Sessions as ROS bags").

#include "pushlab/io/bag_streams.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <map>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

// The shortest text that reads back as the same double.
std::string exact(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, r.ptr);
}

const BagTopic& typed_topic(BagReader& bag, const std::string& topic,
                            const std::string& key,
                            const std::vector<std::string>& types) {
  const BagTopic& t = bag.require_topic(topic, key);
  if (std::find(types.begin(), types.end(), t.datatype) == types.end()) {
    throw_in_file(bag_stream_name(bag.summary().path, topic),
                  fmt::format("message type {} cannot be read as {} "
                              "(named by session.yaml key '{}'); expected {}",
                              t.datatype, key.substr(0, key.find('.')), key,
                              fmt::join(types, " or ")));
  }
  if (t.messages == 0) {
    throw_in_file(
        bag_stream_name(bag.summary().path, topic),
        fmt::format("no messages (named by session.yaml key '{}')", key));
  }
  return t;
}

void biotac_fields(const RosValue& tactile, const std::string& finger,
                   std::vector<std::pair<std::string, double>>* out) {
  const RosMsgSpec& spec = tactile.spec();
  for (size_t i = 0; i < spec.fields.size(); ++i) {
    const RosField& f = spec.fields[i];
    const RosValue& v = tactile[f.name];
    if (f.type == RosType::kMessage || f.type == RosType::kString) continue;
    // The names of biotac.csv's native form: pac<i>, e<i> from 1, tdc ...
    if (!f.is_array) {
      out->push_back({finger + "_" + f.name, v.number()});
      continue;
    }
    const bool electrodes = f.name == "electrodes";
    for (size_t k = 0; k < v.size(); ++k) {
      out->push_back({fmt::format("{}_{}{}", finger, electrodes ? "e" : f.name,
                                  electrodes ? k + 1 : k),
                      v.number_at(k)});
    }
  }
}

}  // namespace

BagDecoder::BagDecoder(const BagReader& bag, const std::string& topic)
    : where_(bag_stream_name(bag.summary().path, topic)) {
  for (const BagConnection* c : bag.connections(topic)) {
    defs_[c] = std::make_unique<RosMsgDefinition>(
        c->datatype, c->message_definition, where_);
  }
}

RosValue BagDecoder::decode(const BagMessage& m, long long index) const {
  return decode_ros_message(*defs_.at(m.connection), m.data, m.size,
                            fmt::format("{} (message {})", where_, index));
}

const RosValue& bag_field(const RosValue& v, const char* name,
                          const std::string& where) {
  const RosValue* f = v.find(name);
  if (!f) {
    throw_in_file(where, fmt::format("{} has no field '{}'; expected the "
                                     "layout of its standard definition",
                                     v.spec().full_name, name));
  }
  return *f;
}

void LagStats::add(long long receive_ns, long long stamp_ns) {
  lags_ms_.push_back(1e-6 * static_cast<double>(receive_ns - stamp_ns));
}

void LagStats::fill(StreamClock& clock) const {
  if (lags_ms_.empty()) return;
  std::vector<double> sorted = lags_ms_;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  clock.lag_median_ms =
      n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  clock.lag_min_ms = sorted.front();
  clock.lag_max_ms = sorted.back();
}

double ros_seconds(long long ns) {
  const long long sec = ns / 1000000000LL;
  return static_cast<double>(sec) +
         1e-9 * static_cast<double>(ns - sec * 1000000000LL);
}

std::string bag_stream_name(const std::string& bag, const std::string& topic) {
  return bag + ":" + topic;
}

const RosValue* header_stamp(const RosValue& message) {
  const RosValue* header = message.find("header");
  const RosValue* stamp = header ? header->find("stamp") : nullptr;
  return stamp && stamp->type() == RosType::kTime ? stamp : nullptr;
}

long long message_time_ns(const RosValue& message, const BagMessage& m,
                          const std::string& time, const std::string& where,
                          long long index) {
  if (time == "receive") return m.receive_ns;
  const RosValue* stamp = header_stamp(message);
  if (!stamp) {
    throw_in_file(where, fmt::format("message {}: {} has no header.stamp; "
                                     "expected the receive time for such a "
                                     "topic (session.yaml `bag: {{time: "
                                     "receive}}`, import's --time receive)",
                                     index, message.spec().full_name));
  }
  const long long ns = stamp->nanoseconds();
  if (ns == 0) {
    throw_in_file(where, fmt::format("message {}: header.stamp is 0 (the "
                                     "publisher did not set it); expected "
                                     "the receive time instead (session.yaml "
                                     "`bag: {{time: receive}}`, import's "
                                     "--time receive)",
                                     index));
  }
  return ns;
}

CameraModel read_bag_camera(BagReader& bag, const std::string& topic) {
  typed_topic(bag, topic, "camera.topic", {"sensor_msgs/CameraInfo"});
  const BagDecoder decoder(bag, topic);
  auto cursor = bag.messages({topic});
  BagMessage m;
  cursor->next(m);
  const RosValue info = decoder.decode(m, 0);
  const std::string& where = decoder.where();
  CameraModel c;
  c.width = static_cast<int>(bag_field(info, "width", where).integer());
  c.height = static_cast<int>(bag_field(info, "height", where).integer());
  const RosValue& k = bag_field(info, "K", where);
  if (k.size() != 9) {
    throw_in_file(
        where, fmt::format("message 0: K has {} values; expected 9", k.size()));
  }
  for (int i = 0; i < 9; ++i) c.camera_matrix.val[i] = k.number_at(i);
  const std::string model(bag_field(info, "distortion_model", where).text());
  const RosValue& d = bag_field(info, "D", where);
  const size_t expected = model == "plumb_bob"             ? 5
                          : model == "rational_polynomial" ? 8
                                                           : 0;
  if (d.size() > 0 && expected == 0) {
    throw_in_file(where, fmt::format("message 0: distortion_model '{}' is "
                                     "not supported; expected plumb_bob or "
                                     "rational_polynomial (or camera.yaml)",
                                     model));
  }
  if (d.size() > 0 && d.size() != expected) {
    throw_in_file(where, fmt::format("message 0: {} D coefficients for {}; "
                                     "expected {}",
                                     d.size(), model, expected));
  }
  for (size_t i = 0; i < d.size(); ++i) c.distortion.push_back(d.number_at(i));
  // All zeros is how drivers say "no distortion".
  if (std::all_of(c.distortion.begin(), c.distortion.end(),
                  [](double v) { return v == 0; })) {
    c.distortion.clear();
  }
  validate_camera_model(where, c);
  return c;
}

BiotacLog read_bag_biotac(BagReader& bag, const std::string& topic,
                          const std::vector<std::string>& fingers,
                          const std::string& push_finger,
                          const std::string& time, StreamClock* clock) {
  typed_topic(bag, topic, "biotac.topic", {"sr_robot_msgs/BiotacAll"});
  const BagDecoder decoder(bag, topic);
  const std::string& where = decoder.where();
  BiotacLog log;
  log.file = where;
  log.ros_form = true;
  LagStats lags;
  std::vector<std::string> names;  // of the first message, in order
  auto cursor = bag.messages({topic});
  BagMessage m;
  long long index = 0;
  for (; cursor->next(m); ++index) {
    const RosValue msg = decoder.decode(m, index);
    const long long t_ns = message_time_ns(msg, m, time, where, index);
    if (const RosValue* stamp = header_stamp(msg)) {
      lags.add(m.receive_ns, stamp->nanoseconds());
    }
    const RosValue& tactiles = bag_field(msg, "tactiles", where);
    std::vector<std::pair<std::string, double>> values;
    for (size_t k = 0; k < tactiles.size() && k < fingers.size(); ++k) {
      biotac_fields(tactiles.element(k), fingers[k], &values);
    }
    if (index == 0) {
      for (const auto& [name, v] : values) names.push_back(name);
    } else if (values.size() != names.size() ||
               !std::equal(names.begin(), names.end(), values.begin(),
                           [](const std::string& n, const auto& p) {
                             return n == p.first;
                           })) {
      throw_in_file(where, fmt::format("message {}: {} values, the first "
                                       "message had {}; expected the same "
                                       "tactiles and array lengths in every "
                                       "message",
                                       index, values.size(), names.size()));
    }
    const double t = ros_seconds(t_ns);
    if (!log.t.empty() && !(t > log.t.back())) {
      throw_in_file(
          where,
          fmt::format("message {}: time {:.9f} s is not after "
                      "the previous message's {:.9f} s; "
                      "expected increasing {} times{}",
                      index, t, log.t.back(),
                      time == "header" ? "header.stamp" : "receive",
                      time == "header" ? " (or `bag: {time: receive}`)" : ""));
    }
    log.t.push_back(t);
    for (const auto& [name, v] : values) {
      const size_t cut = name.find('_');
      if (name.substr(cut + 1) == "pdc") {
        log.pdc[name.substr(0, cut)].push_back(v);
      } else {
        log.extra[name].push_back(v);
      }
    }
  }
  log.extra_channels = static_cast<long>(log.extra.size());
  if (!log.pdc.count(push_finger)) {
    throw_in_file(where,
                  fmt::format("no PDC for push_finger {}: the messages hold "
                              "{} tactiles for biotac.fingers [{}]",
                              push_finger, names.empty() ? 0 : log.pdc.size(),
                              fmt::join(fingers, ", ")));
  }
  if (log.t.size() < 2) {
    throw_in_file(where, fmt::format("expected at least 2 samples, got {}",
                                     log.t.size()));
  }
  if (clock) {
    clock->stream = "biotac";
    clock->topic = topic;
    clock->used = time;
    clock->messages = index;
    lags.fill(*clock);
  }
  return log;
}

PushLog read_bag_pushes(BagReader& bag, const std::string& topic,
                        const std::string& time, StreamClock* clock) {
  bag.require_topic(topic, "pushes.topic");
  const BagDecoder decoder(bag, topic);
  const std::string& where = decoder.where();
  // Fields, not columns: say so before the table's checks would.
  for (const BagConnection* c : bag.connections(topic)) {
    const RosMsgDefinition def(c->datatype, c->message_definition, where);
    for (const char* name :
         {"push_id", "theta_deg", "alpha_deg", "distance_mm"}) {
      if (!def.root().field(name)) {
        throw_in_file(where, fmt::format("message type {} has no field '{}'; "
                                         "expected a push command with fields "
                                         "named as pushes.csv's columns "
                                         "(push_id, theta_deg, alpha_deg, "
                                         "distance_mm, optional t_start, "
                                         "sequence, repeat, label, "
                                         "spring_disp_mm)",
                                         c->datatype, name));
      }
    }
  }
  // The messages become the rows of a push table whose columns are the
  // message's fields: pushes.csv's rules then apply unchanged.
  CsvTable table;
  table.file = where;
  LagStats lags;
  auto cursor = bag.messages({topic});
  BagMessage m;
  long long index = 0;
  for (; cursor->next(m); ++index) {
    const RosValue msg = decoder.decode(m, index);
    std::vector<std::string> header, row;
    const RosMsgSpec& spec = msg.spec();
    for (const RosField& f : spec.fields) {
      const RosValue& v = msg[f.name];
      if (f.is_array || f.type == RosType::kMessage ||
          f.type == RosType::kTime || f.type == RosType::kDuration) {
        continue;
      }
      header.push_back(f.name);
      row.push_back(f.type == RosType::kString ? std::string(v.text())
                                               : exact(v.number()));
    }
    if (std::find(header.begin(), header.end(), "t_start") == header.end()) {
      header.push_back("t_start");
      row.push_back(
          exact(ros_seconds(message_time_ns(msg, m, time, where, index))));
    }
    if (const RosValue* stamp = header_stamp(msg)) {
      lags.add(m.receive_ns, stamp->nanoseconds());
    }
    if (index == 0) table.header = header;
    table.rows.push_back(row);
    table.line_numbers.push_back(index);
  }
  if (clock) {
    clock->stream = "pushes";
    clock->topic = topic;
    clock->used = time;
    clock->messages = index;
    lags.fill(*clock);
  }
  return push_log_from_table(table);
}

}  // namespace pushlab
