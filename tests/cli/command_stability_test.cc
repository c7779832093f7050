// `orthodyn stability` (io/cli/command_stability.h): its cases, the files it writes, and each
// failure mode of its table provoked on a scene that really fails so.

#include "command_stability.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "orthodyn/io/scene.h"
#include "orthodyn/joints/registry.h"
#include "run_cli.h"
#include "stability_cases.h"
#include "stability_output.h"
#include "stability_run.h"

namespace orthodyn::cli::testing {
namespace {

using ::testing::HasSubstr;

StabilityCase CaseNamed(const std::string& name) {
  for (StabilityCase& c : StabilityCases()) {
    if (c.name == name) return c;
  }
  ADD_FAILURE() << "no stability case " << name;
  return {};
}

Scene Load(const std::string& xml, const std::string& source) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  return LoadSceneString(xml, registry, source);
}

TEST(StabilityCases, AreNamedInKebabCaseAndLoadWithLaddersThatDivideTheirDuration) {
  const std::regex kebab("[a-z0-9]+(-[a-z0-9.]+)*");
  std::vector<std::string> names;
  for (const StabilityCase& c : StabilityCases()) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(std::regex_match(c.name, kebab));
    EXPECT_EQ(std::count(names.begin(), names.end(), c.name), 0);
    names.push_back(c.name);
    ASSERT_FALSE(c.steps.empty());
    EXPECT_TRUE(std::is_sorted(c.steps.rbegin(), c.steps.rend()));
    for (const double h : c.steps) {
      const double n = c.duration / h;
      EXPECT_NEAR(n, std::round(n), 1e-9 * n) << "h = " << h;
    }
    EXPECT_EQ(c.integrators.size(), 3u);
    if (c.name == "rope-10000") continue;  // 10000 bodies: loaded by the runs that need it
    const Scene scene = Load(c.scene_xml, c.name);
    EXPECT_EQ(scene.name, c.name);
  }
  for (const char* required :
       {"spring-chain-k1e2", "spring-chain-k1e9", "flyball-a05", "fast-top-1000",
        "intermediate-axis-1e5", "heavy-top-10s", "rope-1000", "rope-10000", "iftomm-a02-thin-rods",
        "iftomm-a02-axial-inertia", "bricard", "pendulum-10-large-steps",
        "off-manifold-four-bar"}) {
    EXPECT_EQ(std::count(names.begin(), names.end(), required), 1) << required;
  }
}

TEST(CliStability, WritesTheTableWithItsHeaderAndEachCaseScene) {
  const std::filesystem::path dir = TempPath("");
  std::filesystem::remove_all(dir);
  const Result r =
      RunCli({"stability", "--out", dir.string(), "--cases", "spring-chain-k1e2, particle"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("case spring-chain-k1e2: rattle "));
  EXPECT_THAT(r.out, HasSubstr("case particle: rattle "));
  const std::vector<std::string> lines = ReadLines(dir / "stability.csv");
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0],
            "case,integrator,largest_stable_h,failure_above,cpu_s,max_position_residual,"
            "energy_drift");
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = CsvCells(lines[i]);
    ASSERT_EQ(cells.size(), 7u) << lines[i];
    EXPECT_EQ(cells[0], i <= 3 ? "spring-chain-k1e2" : "particle");
    // both are stable at some rung, so the largest stable step is a number of the ladder
    ASSERT_FALSE(cells[2].empty()) << lines[i];
    const std::vector<double> ladder = CaseNamed(cells[0]).steps;
    const double h = std::stod(cells[2]);
    EXPECT_TRUE(std::any_of(ladder.begin(), ladder.end(), [&](double s) {
      return std::abs(s - h) <= 1e-12 * s;
    })) << lines[i];
    // empty exactly when the ladder's largest step was the stable one
    EXPECT_EQ(cells[3].empty(), std::abs(h - ladder.front()) <= 1e-12 * h) << lines[i];
    EXPECT_LE(std::stod(cells[5]), kStablePositionResidual) << lines[i];
  }
  // the spring-dampers are not conservative: no energy drift; the particle's pendulum is
  EXPECT_EQ(CsvCells(lines[1])[6], "");
  EXPECT_GE(std::stod(CsvCells(lines[4])[6]), 0.0);
  const std::string md = ReadFile(dir / "stability.md");
  EXPECT_THAT(md, HasSubstr("| case | integrator | largest stable h | failure above |"));
  EXPECT_THAT(md, HasSubstr("- `particle`: "));
  EXPECT_TRUE(IsSceneFile(dir / "scenes" / "particle.xml"));
  std::filesystem::remove_all(dir);
}

TEST(CliStability, AnUnknownCaseIsBadInputNamingTheCases) {
  const Result r = RunCli({"stability", "--out", TempPath("").string(), "--cases", "nope"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--cases: unknown case 'nope'; the cases: spring-chain-k1e2, "));
}

// The failure modes of the table, each on a scene that fails so by itself.

TEST(StabilityFailures, NewtonDivergesOnAFastTopAtAStepTooLongForSimplifiedNewton) {
  const StabilityCase c = CaseNamed("fast-top-1000");
  // 1000 rad/s at h = 5 ms turns the top by 5 rad a step
  const StabilityRung rung = RunStabilityRung(Load(c.scene_xml, c.name), "rattle", 5e-3, 1.0);
  EXPECT_EQ(rung.failure, StabilityFailure::kNewtonDivergence);
  EXPECT_STREQ(StabilityFailureName(rung.failure), "newton-divergence");
  EXPECT_THAT(rung.message, HasSubstr("Newton"));
  EXPECT_THAT(rung.message, HasSubstr("body 'top'"));
}

TEST(StabilityFailures, AnExplicitStepAboveItsLimitOnAStiffSpringIsNotFinite) {
  const StabilityCase c = CaseNamed("spring-chain-k1e9");
  // sqrt(k/m) = 3.2e4 rad/s, the chain's fastest mode about twice that: h ω ≈ 6 > 3.3
  const StabilityRung rung = RunStabilityRung(Load(c.scene_xml, c.name), "dopri5", 1e-4, 1.0);
  EXPECT_EQ(rung.failure, StabilityFailure::kNotFinite);
  EXPECT_THAT(rung.message, HasSubstr("not finite"));
}

TEST(StabilityFailures, AThinRodOnABallJointCannotBeFactored) {
  // no moment about its own axis, which the spherical joint leaves free: M + the joint's rows are
  // singular in that direction at every configuration
  const Scene scene = Load(R"(<scene name="thin-rod-on-a-ball">
      <body name="rod" mass="1"><inertia com="0.5 0 0" ixx="0" iyy="0.083" izz="0.083"/></body>
      <joint name="ball" type="spherical" parent="world" child="rod"/></scene>)",
                           "thin-rod-on-a-ball");
  const StabilityRung rung = RunStabilityRung(scene, "generalized-alpha", 1e-3, 0.1);
  EXPECT_EQ(rung.failure, StabilityFailure::kFactorizationFailure);
  EXPECT_THAT(rung.message, HasSubstr("body 'rod'"));
  EXPECT_THAT(rung.message, HasSubstr("zero principal moment"));
}

TEST(StabilityFailures, ADumbbellFarFromTheOriginLosesItsResidualToRoundOff) {
  // 1e9 m out, a position carries 1e9 ε ≈ 2e-7 m of round-off: the distance joint's residual
  // cannot be held to 1e-8 in world coordinates, however well Newton converges
  const Scene scene = Load(R"(<scene name="far-dumbbell"><gravity xyz="0 0 0"/>
      <body name="a" mass="1" xyz="1e9 0 0"/>
      <body name="b" mass="1" xyz="1000000001 0 0" v="0 1 0"/>
      <joint name="rod" type="distance" parent="a" child="b"><param name="length" value="1"/>
      </joint></scene>)",
                           "far-dumbbell");
  for (const char* integrator : {"rattle", "generalized-alpha", "dopri5"}) {
    const StabilityRung rung = RunStabilityRung(scene, integrator, 1e-3, 1.0);
    EXPECT_EQ(rung.failure, StabilityFailure::kResidualGrowth) << integrator;
    EXPECT_GT(rung.max_position_residual, kStablePositionResidual) << integrator;
    EXPECT_THAT(rung.message, HasSubstr("the position residual grew to")) << integrator;
  }
}

TEST(StabilityFailures, AnExplicitStepAboveItsLimitOnAnUndampedSpringBlowsUpTheEnergy) {
  // ω = 100 rad/s, h ω = 4: beyond DOPRI5's stability interval on the imaginary axis, the
  // amplitude grows every step while every number stays finite
  const Scene scene = Load(R"(<scene name="oscillator"><gravity xyz="0 0 0"/>
      <body name="p" mass="1" xyz="0.01 0 0"/>
      <point_spring_damper name="spring" body_a="world" body_b="p" stiffness="1e4"
                           path="explicit"/></scene>)",
                           "oscillator");
  const StabilityRung rung = RunStabilityRung(scene, "dopri5", 0.04, 10.0);
  EXPECT_EQ(rung.failure, StabilityFailure::kEnergyBlowUp);
  ASSERT_TRUE(rung.energy_drift.has_value());
  EXPECT_GT(rung.energy_growth, kStableEnergyGrowth);
  EXPECT_THAT(rung.message, HasSubstr("the energy grew by"));
  EXPECT_LT(rung.steps, 250);  // caught at a check along the run, before its 250 steps
}

TEST(StabilityAcceptance, GeneralizedAlphaIsStableAtAMillisecondForEveryStiffness) {
  for (const char* name : {"spring-chain-k1e2", "spring-chain-k1e4", "spring-chain-k1e6",
                           "spring-chain-k1e8", "spring-chain-k1e9"}) {
    const StabilityCase c = CaseNamed(name);
    const StabilityRung rung =
        RunStabilityRung(Load(c.scene_xml, c.name), "generalized-alpha", 1e-3, c.duration);
    EXPECT_EQ(rung.failure, StabilityFailure::kNone) << name << ": " << rung.message;
    EXPECT_EQ(rung.steps, 1000) << name;
  }
}

// A 1e9 mass ratio or a 1e-9 kg link makes Ŝ's smallest pivot about 1e-9: the Schur solve alone
// keeps some 7 digits there, and generalized-α's Newton, whose test asks the rows within a few
// floors of round-off, stalled on them at every step above 1e-5. Refined against the unformed
// system (tangent_kkt_schur.cc) the solves keep the digits the unformed system has, and the
// Newton converges at the steps the other integrators take.
TEST(StabilityAcceptance, GeneralizedAlphaConvergesAtExtremeMassRatios) {
  for (const auto& [name, h] : {std::pair<const char*, double>{"mass-ratio-1e-6-in-1e3", 0.01},
                                {"mass-ratio-1e3-in-1e-6", 0.02},
                                {"near-massless-link-1e-9", 1e-3}}) {
    const StabilityCase c = CaseNamed(name);
    const StabilityRung rung =
        RunStabilityRung(Load(c.scene_xml, c.name), "generalized-alpha", h, c.duration);
    EXPECT_EQ(rung.failure, StabilityFailure::kNone) << name << ": " << rung.message;
  }
}

}  // namespace
}  // namespace orthodyn::cli::testing
