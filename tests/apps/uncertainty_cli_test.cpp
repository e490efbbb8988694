// `shipstab uncertainty`: bad input (exit 2, one line naming the flag), the summary against the
// per-sample CSV, reproducibility over threads and shards, invalid samples, Sobol.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.h"

namespace shipstab {
namespace {

using nlohmann::json;

class UncertaintyCli : public test::CliTest {
 protected:
  UncertaintyCli() : CliTest("uncertainty ") {}
  void expect_usage_error(const std::string& args, const std::string& flag) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // Column `name` of a CSV text (header row first).
  static std::vector<std::string> column(const std::string& csv, const std::string& name) {
    std::istringstream in(csv);
    std::string line, cell;
    std::getline(in, line);
    std::vector<std::string> header;
    for (std::istringstream h(line); std::getline(h, cell, ',');) header.push_back(cell);
    const auto col = std::find(header.begin(), header.end(), name) - header.begin();
    std::vector<std::string> out;
    while (std::getline(in, line)) {
      std::istringstream row(line);
      for (long i = 0; std::getline(row, cell, ','); ++i)
        if (i == col) out.push_back(cell);
    }
    return out;
  }
};

TEST_F(UncertaintyCli, BadInputIsOneLineNamingTheFlagExit2) {
  expect_usage_error("--vary a22=gamma:1:2 --samples 10", "--vary");
  expect_usage_error("--vary a22=gamma:1:2 --samples 10", "unknown distribution");
  expect_usage_error("--vary a22=normal:0.3:0 --samples 10", "SD must be > 0");
  expect_usage_error("--vary a22=normal:0.3:-1 --samples 10", "--vary");
  expect_usage_error("--vary a22=uniform:0.4:0.2 --samples 10", "LO = 0.4 must be less than HI");
  expect_usage_error("--vary a22=truncnormal:0.3:0.1:0.5:0.5 --samples 10", "--vary");
  expect_usage_error("--vary a22=normal:0.3:0.03 --samples 0", "--samples");
  expect_usage_error("--vary a22=normal:0.3:0.03 --samples 1e12", "--samples");
  expect_usage_error("--vary a22=normal:0.3:0.03 --samples -5", "--samples");
  expect_usage_error("--vary nosuchkey=normal:1:1 --samples 10", "--vary");
  expect_usage_error("--vary a22 --samples 10", "--vary");
  expect_usage_error("--samples 10", "--vary");
  expect_usage_error(
      "--vary a22=normal:0.3:0.03 --vary added_mass.a22_ratio=normal:0.3:0.03 "
      "--samples 10",
      "twice");
  expect_usage_error("--vary a22=normal:0.3:0.03 --samples 10 --shard 3/2", "--shard");
  expect_usage_error("--vary a22=normal:0.3:0.03 --samples 10 --at-speed -1", "--at-speed");
  expect_usage_error("--vary a22=normal:0.3:0.03 --samples 10 --threads x", "--threads");
  expect_usage_error("--vary a22=normal:0.3:0.03 --samples 10 --sobol --shard 1/2", "--shard");
  expect_usage_error("--vary a22=normal:0.3:0.03 --samples 1e8 --sobol", "--samples");
}

TEST_F(UncertaintyCli, JsonSummaryAgreesWithThePerSampleCsv) {
  const auto r =
      run("--vary a22=uniform:0:0.4 --samples 2001 --seed 3 --at-speed 4 --json --out s.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const std::string csv = test::slurp(dir_ / "s.csv");
  const auto outcome = column(csv, "outcome");
  const auto u = column(csv, "u_crit");
  const auto lam = column(csv, "max_real");
  ASSERT_EQ(u.size(), 2001u);
  // u_crit for the quantiles: crossings, +∞ for "stable-at-every-speed" (a22 ≤ a11).
  std::vector<double> v;
  long stable = 0, unstable = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (outcome[i] == "stable-at-every-speed") {
      ++stable;
      v.push_back(INFINITY);
    } else {
      ASSERT_EQ(outcome[i], "crossing");
      v.push_back(std::stod(u[i]));
    }
    unstable += std::stod(lam[i]) > 0.0;
  }
  std::sort(v.begin(), v.end());
  EXPECT_EQ(j["outcomes"]["stable-at-every-speed"].get<long>(), stable);
  EXPECT_GT(stable, 150);  // P(a22 ≤ 0.05) = 1/8
  EXPECT_EQ(j["u_crit"]["mean"], "inf");
  const double res = j["u_crit"]["quantile_relative_resolution"].get<double>();
  const double p50 = v[1000];  // rank ⌈0.5 · 2001⌉ = 1001
  EXPECT_NEAR(j["u_crit"]["quantiles"]["p50"].get<double>(), p50, 1.0001 * res * p50);
  EXPECT_EQ(j["u_crit"]["quantiles"]["p99"], "inf");
  EXPECT_EQ(j["at_speed"]["p_unstable"]["successes"].get<long>(), unstable);
  EXPECT_EQ(j["at_speed"]["p_unstable"]["trials"].get<long>(), 2001);
  EXPECT_EQ(j["valid"].get<long>(), 2001);
  EXPECT_EQ(j["u_crit"]["histogram"]["edges"].size(), 41u);
}

TEST_F(UncertaintyCli, ShardsAndThreadsReproduceTheSingleRun) {
  const std::string base =
      "--vary a22=normal:0.3:0.05 --vary a11=uniform:0.04:0.06 "
      "--samples 3001 --seed 9 --at-speed 4.5 ";
  ASSERT_EQ(run(base + "--threads 1 --out one.csv").code, 0);
  ASSERT_EQ(run(base + "--threads 2 --out two.csv").code, 0);
  ASSERT_EQ(run(base + "--shard 1/3 --out s1.csv").code, 0);
  ASSERT_EQ(run(base + "--shard 2/3 --no-header --out s2.csv").code, 0);
  ASSERT_EQ(run(base + "--shard 3/3 --no-header --out s3.csv").code, 0);
  const std::string one = test::slurp(dir_ / "one.csv");
  EXPECT_EQ(lines(one), 3002);
  EXPECT_EQ(test::slurp(dir_ / "two.csv"), one);
  EXPECT_EQ(
      test::slurp(dir_ / "s1.csv") + test::slurp(dir_ / "s2.csv") + test::slurp(dir_ / "s3.csv"),
      one);
  auto summary = [&](const std::string& extra) {
    json j = json::parse(run(base + "--json " + extra).out);
    j.erase("seconds");
    j.erase("threads");
    return j;
  };
  EXPECT_EQ(summary("--threads 1"), summary("--threads 2"));
}

TEST_F(UncertaintyCli, InvalidSamplesAreCountedAndNamed) {
  const auto r = run("--vary a22=normal:0.1:0.2 --samples 500 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  const long invalid = j["invalid"].get<long>();
  EXPECT_GT(invalid, 100);
  EXPECT_EQ(j["valid"].get<long>() + invalid, 500);
  EXPECT_EQ(j["u_crit"]["count"].get<long>(), 500 - invalid);
  EXPECT_NE(j["first_invalid"]["reason"].get<std::string>().find("added_mass.a22_ratio"),
            std::string::npos);
  // Every sample invalid: exit 1, one line.
  const auto all = run("--vary a22=uniform:-2:-1 --samples 50");
  EXPECT_EQ(all.code, 1);
  EXPECT_EQ(lines(all.err), 1);
  EXPECT_NE(all.err.find("every sample is invalid"), std::string::npos);
}

TEST_F(UncertaintyCli, SobolIndicesOfTheCriticalSpeed) {
  const auto r =
      run("--vary a22=normal:0.3:0.03 --vary a33=uniform:0.2:0.4 --samples 500 "
          "--sobol --bootstrap 50 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["evaluations"].get<long>(), 500 * 4);
  const auto& idx = j["outputs"]["u_crit"]["indices"];
  ASSERT_EQ(idx.size(), 2u);
  EXPECT_EQ(idx[0]["key"], "added_mass.a22_ratio");
  EXPECT_NEAR(idx[0]["total"]["estimate"].get<double>(), 1.0, 0.05);
  EXPECT_EQ(idx[1]["total"]["estimate"].get<double>(), 0.0);  // a33 does not enter eq. (24)
  EXPECT_LE(idx[0]["first"]["lo"].get<double>(), idx[0]["first"]["hi"].get<double>());
}

}  // namespace
}  // namespace shipstab
