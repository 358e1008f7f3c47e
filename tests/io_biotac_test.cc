// biotac.csv (native and rostopic -p forms) and pushes.csv.

#include <gtest/gtest.h>

#include <sstream>

#include "io_test_session.h"
#include "pushlab/io/biotac_log.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/push_log.h"

namespace pushlab {
namespace {

using testing::test_dir;
using testing::write_text;

const std::vector<std::string> kShadowOrder{"ff", "mf", "rf", "lf", "th"};

BiotacLog read_text_log(const std::string& name, const std::string& text,
                        const std::string& push_finger = "ff") {
  const auto dir = test_dir(name);
  write_text(dir / "biotac.csv", text);
  return read_biotac_log((dir / "biotac.csv").string(), kShadowOrder,
                         push_finger);
}

std::string biotac_error(const std::string& name, const std::string& text,
                         const std::string& push_finger = "ff") {
  try {
    read_text_log(name, text, push_finger);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

// PDC of tactile k in sample i: the native log's th/ff values for th/ff.
int pdc_value(size_t k, int i) {
  if (kShadowOrder[k] == "ff") return 1800 + i;
  if (kShadowOrder[k] == "th") return 2000 + i % 7;
  return 100 * static_cast<int>(k) + i;
}

enum class Layout { kOldScalars, kFixedArray, kListCells };

// rostopic echo -p /rh/tactile for 250 samples at 100 Hz from t = 1.7e9 s.
std::string ros_text(Layout layout) {
  std::ostringstream s;
  s << "%time,field.header.seq,field.header.stamp,field.header.frame_id";
  const int pac_count = layout == Layout::kOldScalars ? 2 : 22;
  for (int k = 0; k < 5; ++k) {
    const std::string p = ",field.tactiles" + std::to_string(k) + ".";
    if (layout == Layout::kListCells) {
      s << p << "pac";
    } else {
      for (int j = 0; j < pac_count; ++j) s << p << "pac" << j;
    }
    s << p << "pdc" << p << "tac" << p << "tdc";
    if (layout == Layout::kListCells) {
      s << p << "electrodes";
    } else {
      for (int j = 0; j < 19; ++j) s << p << "electrodes" << j;
    }
  }
  s << "\n";
  for (int i = 0; i < 250; ++i) {
    const long long ns = 1700000000000000000LL + i * 10000000LL;
    s << ns << "," << i << "," << ns << ",rh_palm";
    for (size_t k = 0; k < 5; ++k) {
      const auto list = [&](int n, int base, bool square) {
        s << (square ? "\"[" : "(");
        for (int j = 0; j < n; ++j) s << (j ? ", " : "") << base + j;
        s << (square ? "]\"" : ")");
      };
      if (layout == Layout::kListCells) {
        s << ",";
        list(22, 2000 + i, false);  // unquoted tuple, as str(tuple)
      } else {
        for (int j = 0; j < pac_count; ++j) s << "," << 2000 + i + j;
      }
      s << "," << pdc_value(k, i) << "," << 30 + k << "," << 2500 + i;
      if (layout == Layout::kListCells) {
        s << ",";
        list(19, 3000 - i, true);  // quoted list
      } else {
        for (int j = 0; j < 19; ++j) s << "," << 3000 - i + j;
      }
    }
    s << "\n";
  }
  return s.str();
}

TEST(IoBiotac, NativeFormReadsPdcAndExtras) {
  const BiotacLog log =
      read_text_log("biotac-native", testing::native_biotac_text());
  EXPECT_FALSE(log.ros_form);
  ASSERT_EQ(log.t.size(), 250u);
  EXPECT_DOUBLE_EQ(log.t[10], 0.1);
  EXPECT_EQ(log.pdc.at("ff")[5], 1805);
  EXPECT_EQ(log.pdc.at("th")[8], 2001);
  EXPECT_EQ(log.extra.at("ff_e1")[3], 2997);
  EXPECT_EQ(log.pdc.count("mf"), 0u);
  EXPECT_NEAR(log.median_interval(), 0.01, 1e-12);
  EXPECT_TRUE(log.gaps().empty());
}

TEST(IoBiotac, RosFormInAllThreeLayoutsReadsTheNativePdc) {
  const BiotacLog native =
      read_text_log("biotac-native2", testing::native_biotac_text());
  const Layout layouts[] = {Layout::kOldScalars, Layout::kFixedArray,
                            Layout::kListCells};
  int n = 0;
  for (Layout layout : layouts) {
    SCOPED_TRACE(n);
    const BiotacLog ros =
        read_text_log("biotac-ros-" + std::to_string(n++), ros_text(layout));
    EXPECT_TRUE(ros.ros_form);
    ASSERT_EQ(ros.t.size(), native.t.size());
    for (size_t i = 0; i < ros.t.size(); ++i) {
      ASSERT_NEAR(ros.t[i] - 1.7e9, native.t[i], 1e-6) << i;
    }
    EXPECT_EQ(ros.pdc.at("ff"), native.pdc.at("ff"));
    EXPECT_EQ(ros.pdc.at("th"), native.pdc.at("th"));
    EXPECT_EQ(ros.pdc.at("rf")[4], 204);
    EXPECT_EQ(ros.pdc.size(), 5u);
    EXPECT_EQ(ros.extra.at("lf_tac")[0], 33);
    EXPECT_EQ(ros.extra.at("ff_tdc")[9], 2509);
    // Electrodes count from 1 like the native naming.
    EXPECT_EQ(ros.extra.at("ff_e1")[3], 2997);
    EXPECT_EQ(ros.extra.at("th_e19")[0], 3018);
    EXPECT_EQ(ros.extra.count("ff_e0"), 0u);
    EXPECT_EQ(ros.extra.at("mf_pac1")[2], 2003);
    EXPECT_EQ(ros.extra.count("ff_pac21"),
              layout == Layout::kOldScalars ? 0u : 1u);
  }
}

TEST(IoBiotac, HonoursFingerOrderAndRejectsRaggedRosRows) {
  const auto dir = test_dir("biotac-order");
  write_text(dir / "biotac.csv", ros_text(Layout::kOldScalars));
  const BiotacLog log =
      read_biotac_log((dir / "biotac.csv").string(), {"th", "ff"}, "th");
  EXPECT_EQ(log.pdc.size(), 2u);
  EXPECT_EQ(log.pdc.at("th")[7], pdc_value(0, 7));  // tactiles0 is th here
  // A variable-length array that changes length makes a ragged row.
  std::string text = ros_text(Layout::kFixedArray);
  const size_t line3 = text.find('\n', text.find('\n') + 1) + 1;
  text.insert(text.find('\n', line3), ",17");
  const std::string msg = biotac_error("biotac-ragged", text);
  EXPECT_NE(msg.find("biotac.csv:3: expected 224 cells as in the header, got "
                     "225"),
            std::string::npos)
      << msg;
  std::string lists = ros_text(Layout::kListCells);
  const size_t at = lists.find("(2001, 2002");
  lists.replace(at, 11, "(2001");
  const std::string msg2 = biotac_error("biotac-list-len", lists);
  EXPECT_NE(msg2.find("biotac.csv:3: column 'field.tactiles0.pac': expected "
                      "22 values as in the first sample"),
            std::string::npos)
      << msg2;
}

TEST(IoBiotac, GapsAreIntervalsLongerThanTheThreshold) {
  BiotacLog log;
  for (int i = 0; i < 100; ++i) log.t.push_back(i * 0.01 + (i >= 50 ? 0.5 : 0));
  const auto gaps = log.gaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].t_from, 0.49, 1e-12);
  EXPECT_NEAR(gaps[0].t_to, 1.0, 1e-12);
}

TEST(IoBiotac, RejectsBadLogsNamingFileLineAndColumn) {
  struct Case {
    std::string text;
    std::string expect;
  } cases[] = {
      {"t,ff_pdc\n0,1\n0.01,abc\n",
       "biotac.csv:3: column 'ff_pdc': expected a finite number, got 'abc'"},
      {"t,ff_pdc\n0,1\n0.01,nan\n",
       "biotac.csv:3: column 'ff_pdc': expected a finite number, got 'nan'"},
      {"t,ff_pdc\n0,1\n0.01,\n",
       "biotac.csv:3: column 'ff_pdc': expected a finite number, got ''"},
      {"t,ff_pdc\n0,1\n0.02,2\n0.01,3\n",
       "biotac.csv:4: time 0.01 s goes back before the previous sample's 0.02 "
       "s (line 3)"},
      {"t,ff_pdc\n0,1\n0,2\n", "biotac.csv:3: time 0 s repeats"},
      {"t,th_pdc\n0,1\n0.01,2\n",
       "biotac.csv:1: missing column 'ff_pdc' for push_finger ff"},
      {"t,ff_pdc\n0,1\n", "biotac.csv: expected at least 2 samples, got 1"},
      {"", "biotac.csv: empty file"},
      {"time,ff_pdc\n0,1\n0.1,2\n",
       "biotac.csv:1: missing required column 't'"},
      {"%time,field.tactiles1.pdc\n1,2\n2,3\n",
       "biotac.csv: missing column 'field.tactiles0.pdc' for push_finger ff"},
      {"%time,field.tactiles0.pdc\n1000,2\nx,3\n",
       "biotac.csv:3: column '%time': expected integer nanoseconds, got 'x'"},
      {"%time,field.tactiles0.pdc\n1000,2\n2000,inf\n",
       "biotac.csv:3: column 'field.tactiles0.pdc': expected a finite number, "
       "got 'inf'"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string msg =
        biotac_error("biotac-bad-" + std::to_string(i++), c.text);
    EXPECT_NE(msg.find(c.expect), std::string::npos)
        << "got: " << msg << "\nexpected: " << c.expect;
  }
}

PushLog push_log(const std::string& name, const std::string& text) {
  const auto dir = test_dir(name);
  write_text(dir / "pushes.csv", text);
  return read_push_log((dir / "pushes.csv").string());
}

TEST(IoPushLog, ReadsStandardAndCarriedColumns) {
  const PushLog log = push_log(
      "pushes-ok",
      "push_id,t_start,theta_deg,alpha_deg,distance_mm,repeat,operator,label,"
      "spring_disp_mm\n"
      "3,12.5,-60,-45,8,1,ana,a,0.5\n"
      "4,21.5,-60,-30,12,,ben,,\n");
  ASSERT_EQ(log.pushes.size(), 2u);
  EXPECT_EQ(log.carried_columns, std::vector<std::string>{"operator"});
  const PushCommand& p = log.pushes[0];
  EXPECT_EQ(p.push_id, 3);
  EXPECT_EQ(p.t_start, 12.5);
  EXPECT_EQ(p.theta_deg, -60);
  EXPECT_EQ(p.alpha_deg, -45);
  EXPECT_EQ(p.distance_mm, 8);
  EXPECT_EQ(p.sequence, 0);
  EXPECT_EQ(p.repeat, 1);
  EXPECT_EQ(p.label, "a");
  EXPECT_EQ(p.spring_disp_mm, 0.5);
  EXPECT_EQ(p.carried, std::vector<std::string>{"ana"});
  EXPECT_EQ(p.line, 2);
  EXPECT_FALSE(log.pushes[1].repeat.has_value());
  EXPECT_FALSE(log.pushes[1].spring_disp_mm.has_value());
}

TEST(IoPushLog, RejectsBadLogs) {
  const std::string h = "push_id,t_start,theta_deg,alpha_deg,distance_mm\n";
  struct Case {
    std::string text;
    std::string expect;
  } cases[] = {
      {h + "0,1,0,0,8\n1,2,0,0,8\n0,3,0,0,8\n",
       "pushes.csv:4: duplicate push_id 0 (first on line 2)"},
      {"push_id,t_start,theta_deg,distance_mm\n0,1,0,8\n",
       "pushes.csv:1: missing required column 'alpha_deg'"},
      {h + "0,1,0,0,0\n",
       "pushes.csv:2: column 'distance_mm': expected a "
       "positive push distance, got '0'"},
      {h + "0.5,1,0,0,8\n",
       "pushes.csv:2: column 'push_id': expected an "
       "integer, got '0.5'"},
      {h + "0,1,0,-inf,8\n",
       "pushes.csv:2: column 'alpha_deg': expected a "
       "finite number, got '-inf'"},
      {h, "pushes.csv: no pushes"},
  };
  int i = 0;
  for (const auto& c : cases) {
    std::string msg = "accepted";
    try {
      push_log("pushes-bad-" + std::to_string(i++), c.text);
    } catch (const InputError& e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find(c.expect), std::string::npos)
        << "got: " << msg << "\nexpected: " << c.expect;
  }
}

}  // namespace
}  // namespace pushlab
