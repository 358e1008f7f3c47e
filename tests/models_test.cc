// lib/stats regression and Student-t, lib/models laws (issue 5): values
// against an independent reference (scipy via /usr/bin/python3, or closed
// forms), and the coverage of the 95 % intervals over simulated tables.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "pushlab/models/bootstrap.h"
#include "pushlab/models/direction_fit.h"
#include "pushlab/models/law_fits.h"
#include "pushlab/models/linear_law.h"
#include "pushlab/stats/linear_regression.h"
#include "pushlab/stats/student_t.h"
#include "test_support.h"

namespace pushlab {
namespace {

using test::run;

// Runs a python snippet with numpy/scipy and returns the numbers it prints.
std::vector<double> python_numbers(const std::string& script) {
  // One folder per test: ctest runs the tests of this file in parallel.
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir =
      test::fresh_dir(std::string("models_python_") + info->test_suite_name() +
                      "_" + info->name());
  test::write_text(dir / "ref.py", script);
  const test::RunResult r =
      run("/usr/bin/python3 " + (dir / "ref.py").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::istringstream in(r.output);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

std::string exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string list_text(const std::vector<double>& v) {
  std::string s = "[";
  char buf[40];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, "%.17g,", x);
    s += buf;
  }
  return s + "]";
}

void expect_rel(double actual, double expected, double rel = 1e-6) {
  EXPECT_NEAR(actual, expected, rel * std::max(1e-12, std::fabs(expected)))
      << "expected " << expected;
}

TEST(StudentT, QuantilesAndCdfMatchScipy) {
  const std::vector<double> dofs{1, 2, 3, 5, 10, 30, 1000};
  const std::vector<double> ps{0.975, 0.9, 0.6, 0.995};
  std::string script = "from scipy import stats\n";
  for (double d : dofs)
    for (double p : ps)
      script += "print(repr(stats.t.ppf(" + std::to_string(p) + ", " +
                std::to_string(d) + ")), repr(stats.t.cdf(-1.3, " +
                std::to_string(d) + ")), repr(stats.t.cdf(" +
                exact(student_t_quantile(p, d)) + ", " + std::to_string(d) +
                ")))\n";
  script += "print(repr(stats.norm.ppf(0.975)))\n";
  const std::vector<double> ref = python_numbers(script);
  ASSERT_EQ(ref.size(), dofs.size() * ps.size() * 3 + 1);
  size_t k = 0;
  for (double d : dofs) {
    for (double p : ps) {
      // scipy's ppf is itself good to ~1e-9 (its cdf at its ppf is off by
      // that much); its cdf at our quantile is the sharper check.
      expect_rel(student_t_quantile(p, d), ref[k++], 1e-8);
      expect_rel(student_t_cdf(-1.3, d), ref[k++], 1e-10);
      EXPECT_NEAR(ref[k++], p, 1e-12) << "t(" << d << ") at q(" << p << ")";
    }
  }
  expect_rel(normal_quantile(0.975), ref[k], 1e-9);
  EXPECT_DOUBLE_EQ(student_t_quantile(0.025, 7), -student_t_quantile(0.975, 7));
}

TEST(LinearRegression, LineMatchesScipyLinregress) {
  const std::vector<double> x{2, 4, 4, 6, 8, 8, 10, 12};
  const std::vector<double> y{-3.1, 4.2, 3.5, 12.0, 19.8, 20.9, 27.1, 35.3};
  const LineLaw l = fit_line_law(x, y);
  const std::vector<double> ref = python_numbers(
      "from scipy import stats\nimport numpy as np\n"
      "x=np.array(" +
      list_text(x) + ");y=np.array(" + list_text(y) +
      ")\n"
      "r=stats.linregress(x,y)\nt=stats.t.ppf(0.975,len(x)-2)\n"
      "res=y-(r.slope*x+r.intercept)\n"
      "print(repr(r.slope),repr(r.intercept),repr(r.stderr),"
      "repr(r.intercept_stderr),repr(r.rvalue**2),"
      "repr(np.sqrt(res@res/(len(x)-2))),repr(r.slope-t*r.stderr),"
      "repr(r.intercept+t*r.intercept_stderr))\n");
  ASSERT_EQ(ref.size(), 8u);
  const auto& p = l.fit.params;
  expect_rel(p[0].value, ref[0]);
  expect_rel(p[1].value, ref[1]);
  expect_rel(p[0].se, ref[2]);
  expect_rel(p[1].se, ref[3]);
  expect_rel(l.fit.r2, ref[4]);
  expect_rel(l.fit.resid_sd, ref[5]);
  expect_rel(p[0].ci_low, ref[6]);
  expect_rel(p[1].ci_high, ref[7]);
  EXPECT_EQ(l.fit.n, 8);
}

TEST(LinearRegression, MissingValuesAreLeftOutAndCounted) {
  const double nan = std::nan("");
  const LineLaw with =
      fit_line_law({1, 2, 3, nan, 5, 6}, {1, 2.1, nan, 9, 5.2, 5.9});
  const LineLaw without = fit_line_law({1, 2, 5, 6}, {1, 2.1, 5.2, 5.9});
  EXPECT_EQ(with.left_out, 2);
  EXPECT_EQ(with.fit.n, 4);
  EXPECT_DOUBLE_EQ(with.fit.params[0].value, without.fit.params[0].value);
}

TEST(LinearRegression, DegenerateDesignsAreErrorsNotNumbers) {
  EXPECT_THROW(
      {
        try {
          fit_line_law({8, 8, 8, 8}, {1, 2, 3, 4});
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("slope is not identifiable"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      std::invalid_argument);
  // Two points: a line through them, but no uncertainty.
  EXPECT_THROW(fit_line_law({1, 2}, {1, 2}), std::invalid_argument);
  // Collinear columns of a map: pk2 = 2 pk1.
  try {
    fit_linear_map({{1, 2, 3, 4, 5}, {2, 4, 6, 8, 10}}, {"pk1", "pk2"},
                   {1, 2, 3, 5, 4});
    ADD_FAILURE() << "collinear columns fitted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos)
        << e.what();
  }
}

TEST(LinearMap, MatchesNumpyLstsq) {
  const std::vector<double> a{1, 2, 3, 4, 5, 6, 7}, b{0.5, -1, 2, 0, 3, 1, -2},
      y{2.1, 1.0, 6.2, 4.9, 10.1, 8.8, 3.7};
  const LinearMap m = fit_linear_map({a, b}, {"a", "b"}, y);
  const std::vector<double> ref = python_numbers(
      "import numpy as np\nX=np.column_stack([" + list_text(a) + "," +
      list_text(b) + ",np.ones(7)])\ny=np.array(" + list_text(y) +
      ")\n"
      "beta=np.linalg.lstsq(X,y,rcond=None)[0]\nr=y-X@beta\n"
      "s2=r@r/(7-3)\nC=s2*np.linalg.inv(X.T@X)\n"
      "print(*[repr(v) for v in beta], *[repr(v) for v in "
      "np.sqrt(np.diag(C))])\n");
  ASSERT_EQ(ref.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    expect_rel(m.fit.params[k].value, ref[k]);
    expect_rel(m.fit.params[k].se, ref[3 + k]);
  }
  EXPECT_EQ(m.fit.params[2].name, "intercept");
}

std::vector<double> noisy_direction(const std::vector<double>& alpha, double a,
                                    double phi, double sd, std::mt19937& rng) {
  std::normal_distribution<double> noise(0, sd);
  std::vector<double> d;
  for (double x : alpha)
    d.push_back(a * std::cos((x - phi) * M_PI / 180) + noise(rng));
  return d;
}

TEST(DirectionFit, MatchesScipyCurveFit) {
  std::mt19937 rng(11);
  std::vector<double> alpha;
  for (int k = 0; k < 3; ++k)
    for (double x = -60; x <= 60; x += 15) alpha.push_back(x);
  const std::vector<double> delta = noisy_direction(alpha, 5.1, 12.6, 0.3, rng);
  for (bool offset : {false, true}) {
    const DirectionFit d = fit_direction(alpha, delta, {FitLoss::kL2, offset});
    const std::vector<double> ref = python_numbers(
        "import numpy as np\nfrom scipy.optimize import curve_fit\n"
        "a=np.array(" +
        list_text(alpha) + ");d=np.array(" + list_text(delta) + ")\n" +
        (offset ? "f=lambda x,A,p,c: A*np.cos(np.radians(x-p))+c\np0=[5,10,0]\n"
                : "f=lambda x,A,p: A*np.cos(np.radians(x-p))\np0=[5,10]\n") +
        "b,C=curve_fit(f,a,d,p0=p0,xtol=1e-15,ftol=1e-15,gtol=1e-15)\n"
        "print(*[repr(v) for v in b],*[repr(v) for v in "
        "np.sqrt(np.diag(C))])\n");
    const size_t p = offset ? 3 : 2;
    ASSERT_EQ(ref.size(), 2 * p);
    for (size_t k = 0; k < p; ++k) {
      expect_rel(d.fit.params[k].value, ref[k]);
      expect_rel(d.fit.params[k].se, ref[p + k]);
    }
  }
}

TEST(DirectionFit, RobustLossIgnoresASlip) {
  std::mt19937 rng(5);
  std::vector<double> alpha;
  for (int k = 0; k < 3; ++k)
    for (double x = -60; x <= 60; x += 15) alpha.push_back(x);
  std::vector<double> delta = noisy_direction(alpha, 5.1, 12.6, 0.1, rng);
  delta[4] = -3;  // a slip: the object turned back
  const DirectionFit l2 = fit_direction(alpha, delta, {FitLoss::kL2, false});
  for (FitLoss loss : {FitLoss::kHuber, FitLoss::kCauchy}) {
    const DirectionFit r = fit_direction(alpha, delta, {loss, false});
    EXPECT_LT(std::fabs(r.fit.params[0].value - 5.1),
              std::fabs(l2.fit.params[0].value - 5.1));
    EXPECT_NEAR(r.fit.params[1].value, 12.6, 1.0);
    EXPECT_GT(r.loss_scale, 0);
  }
}

TEST(DirectionFit, DegenerateAnglesAreErrors) {
  try {
    fit_direction({15, 15, 15, 15}, {1, 2, 3, 4}, {});
    ADD_FAILURE() << "one angle fitted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("same alpha_deg"), std::string::npos);
  }
  EXPECT_THROW(fit_direction({0, 30}, {1, 2}, {}), std::invalid_argument);
  EXPECT_THROW(
      fit_direction({0, 30, 0, 30}, {1, 2, 1, 2}, {FitLoss::kL2, true}),
      std::invalid_argument);
}

std::vector<double> line_refit(const std::vector<double>& x,
                               const std::vector<double>& y,
                               const std::vector<size_t>& pick) {
  std::vector<double> bx, by;
  for (size_t i : pick) bx.push_back(x[i]), by.push_back(y[i]);
  const LineLaw l = fit_line_law(bx, by);
  return {l.fit.params[0].value, l.fit.params[1].value};
}

// The rotation off the expected axis per push, by hand (3-4-5 triangles):
// the sign of delta does not matter, rounding past |V_r| is 0, visual_ok =
// 0 or an empty rot_deg is missing.
TEST(RotationalError, PerPushOfAHandMadeTable) {
  const CsvTable csv = parse_csv(
      "theta_deg,alpha_deg,distance_mm,rot_deg,delta_deg,visual_ok\n"
      "0,0,4,5,3,1\n0,0,5,5,-3,1\n0,0,6,3,3.0000001,1\n0,0,7,13,12,1\n"
      "0,0,8,10,6,0\n0,0,9,,6,1\n",
      "t.csv");
  const std::vector<double> e =
      rotational_errors_deg(csv, read_push_table(csv));
  ASSERT_EQ(e.size(), 6u);
  EXPECT_NEAR(e[0], 4, 1e-12);
  EXPECT_NEAR(e[1], 4, 1e-12);
  EXPECT_EQ(e[2], 0);
  EXPECT_NEAR(e[3], 5, 1e-12);
  EXPECT_TRUE(std::isnan(e[4]));
  EXPECT_TRUE(std::isnan(e[5]));
  const CsvTable no_rot =
      parse_csv("theta_deg,alpha_deg,distance_mm,delta_deg\n0,0,4,3\n", "n");
  EXPECT_TRUE(rotational_errors_deg(no_rot, read_push_table(no_rot)).empty());
}

TEST(Bootstrap, DeterministicCloseToTheTIntervalAndSkipsDegenerateResamples) {
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(4 + i % 7);
    y.push_back(3.79 * x.back() - 10.75 + noise(rng));
  }
  const Refit refit = [&](const std::vector<size_t>& pick) {
    return line_refit(x, y, pick);
  };
  const BootstrapResult a = case_bootstrap(x.size(), 400, 20170, refit);
  const BootstrapResult b = case_bootstrap(x.size(), 400, 20170, refit);
  ASSERT_EQ(a.params.size(), 2u);
  EXPECT_EQ(a.params[0].ci_low, b.params[0].ci_low);
  EXPECT_EQ(a.params[1].se, b.params[1].se);
  const LineLaw l = fit_line_law(x, y);
  EXPECT_NEAR(a.params[0].se, l.fit.params[0].se, 0.25 * l.fit.params[0].se);
  EXPECT_LT(a.params[0].ci_low, l.fit.params[0].value);
  EXPECT_GT(a.params[0].ci_high, l.fit.params[0].value);
  // Three points on two x values: many resamples have one x only.
  const std::vector<double> x3{1, 1, 2}, y3{1, 2, 3};
  const BootstrapResult c =
      case_bootstrap(3, 50, 1, [&](const std::vector<size_t>& pick) {
        return line_refit(x3, y3, pick);
      });
  EXPECT_GT(c.failed, 0);
  EXPECT_EQ(c.resamples, 50);
}

// Coverage (issue 5): over 400 simulated tables (fixed seed: the same
// tables every run) each 95 % interval covers the truth in 92-98 %.
TEST(Coverage, LineLawIntervalsCoverTheTruth) {
  std::mt19937 rng(20170);
  std::normal_distribution<double> noise(0, 1.5);
  const int tables = 400;
  int slope = 0, intercept = 0;
  for (int t = 0; t < tables; ++t) {
    std::vector<double> x, y;
    for (int rep = 0; rep < 3; ++rep)
      for (double pl = 4; pl <= 10; pl += 2) {
        x.push_back(pl);
        y.push_back(3.79 * pl - 10.75 + noise(rng));
      }
    const LineLaw l = fit_line_law(x, y);
    slope += l.fit.params[0].ci_low <= 3.79 && 3.79 <= l.fit.params[0].ci_high;
    intercept +=
        l.fit.params[1].ci_low <= -10.75 && -10.75 <= l.fit.params[1].ci_high;
  }
  std::printf("line law coverage: slope %d, intercept %d of %d\n", slope,
              intercept, tables);
  EXPECT_GE(slope, 0.92 * tables);
  EXPECT_LE(slope, 0.98 * tables);
  EXPECT_GE(intercept, 0.92 * tables);
  EXPECT_LE(intercept, 0.98 * tables);
}

TEST(Coverage, DirectionLawIntervalsCoverTheTruth) {
  std::mt19937 rng(4061);
  std::vector<double> alpha;
  for (int k = 0; k < 3; ++k)
    for (double x = -60; x <= 60; x += 15) alpha.push_back(x);
  const int tables = 400;
  int amplitude = 0, phase = 0;
  for (int t = 0; t < tables; ++t) {
    const DirectionFit d =
        fit_direction(alpha, noisy_direction(alpha, 5.1, 12.6, 0.5, rng), {});
    amplitude +=
        d.fit.params[0].ci_low <= 5.1 && 5.1 <= d.fit.params[0].ci_high;
    phase += d.fit.params[1].ci_low <= 12.6 && 12.6 <= d.fit.params[1].ci_high;
  }
  std::printf("direction law coverage: amplitude %d, phase %d of %d\n",
              amplitude, phase, tables);
  EXPECT_GE(amplitude, 0.92 * tables);
  EXPECT_LE(amplitude, 0.98 * tables);
  EXPECT_GE(phase, 0.92 * tables);
  EXPECT_LE(phase, 0.98 * tables);
}

}  // namespace
}  // namespace pushlab
