// `orthodyn simulate SCENE` (io/cli/scene_simulate.h): a scene is told by its root element, its
// settings are the defaults that flags override, --out writes its <output>, and bad input is
// exit status 2 with file:line.

#include "scene_simulate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_cli.h"

namespace orthodyn::cli::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// A free ball thrown upwards, and a pendulum hinged to the world: the scene's own settings are
// generalized-α with ρ∞ = 0.7, h = 0.1 s and 0.3 s.
std::filesystem::path WriteScene() {
  const std::filesystem::path file = TempPath(".scene");  // not .xml: told by <scene>
  std::ofstream(file) << R"(<scene name='throw'>
  <gravity xyz='0 0 -9.81'/>
  <body name='ball' mass='0.2' xyz='0 0 1' v='0.3 0 0.5'>
    <inertia ixx='1e-4' iyy='1e-4' izz='1e-4'/>
  </body>
  <body name='arm' mass='1'><inertia com='0 0 -0.5' ixx='0.08' iyy='0.08' izz='0.001'/></body>
  <joint name='hinge' type='revolute' parent='world' child='arm' axis='0 1 0'/>
  <state><joint name='hinge' q='0.3'/></state>
  <integrator name='generalized-alpha' h='0.1' rho_infinity='0.7'/>
  <duration value='0.3'/>
  <output bodies='ball' joints='hinge'/>
</scene>)";
  return file;
}

std::vector<double> CsvRow(const std::string& line) {
  std::vector<double> x;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');)
    x.push_back(std::strtod(cell.c_str(), nullptr));
  return x;
}

TEST(CliSceneSimulate, RunsWithTheScenesOwnSettings) {
  const std::filesystem::path file = WriteScene();
  const Result r = RunCli({"simulate", file.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, StartsWith("scene: throw (" + file.string() + ")\n"));
  EXPECT_THAT(r.out, HasSubstr("integrator: generalized-alpha (rho_infinity 0.7)\n"));
  EXPECT_THAT(r.out, HasSubstr("dt: 0.1 s\n"));
  EXPECT_THAT(r.out, HasSubstr("status: ok\n"));
  EXPECT_THAT(r.out, HasSubstr("steps: 3\n"));
  EXPECT_THAT(r.out, HasSubstr("simulated time: 0.3 s\n"));
}

// Flags override the scene. RATTLE (velocity Verlet) integrates a constant force exactly, so the
// free ball's height after 5 steps is z0 + v0 t − g t²/2 to the round-off of 5 steps (1e-15).
TEST(CliSceneSimulate, FlagsOverrideTheSceneAndOutWritesItsOutput) {
  const std::filesystem::path file = WriteScene();
  const std::filesystem::path out = TempPath(".csv");
  const Result r = RunCli({"simulate", file.string(), "--integrator", "rattle", "--duration",
                           "0.05", "--dt", "0.01", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("integrator: rattle\n"));
  EXPECT_THAT(r.out, HasSubstr("steps: 5\n"));
  const std::vector<std::string> lines = ReadLines(out);
  ASSERT_EQ(lines.size(), 1u + 6u);
  EXPECT_EQ(lines[0],
            "t,ball.x,ball.y,ball.z,ball.R00,ball.R01,ball.R02,ball.R10,ball.R11,ball.R12,"
            "ball.R20,ball.R21,ball.R22,q.hinge,v.hinge");
  const std::vector<double> first = CsvRow(lines[1]), last = CsvRow(lines.back());
  ASSERT_EQ(last.size(), 15u);
  EXPECT_EQ(first[13], 0.3);  // q.hinge from <state>
  const double t = 0.05;
  EXPECT_NEAR(last[0], t, 1e-15);
  EXPECT_NEAR(last[1], 0.3 * t, 1e-15);
  EXPECT_NEAR(last[3], 1.0 + 0.5 * t - 0.5 * 9.81 * t * t, 1e-15);
  EXPECT_LT(last[13], 0.3);  // the pendulum falls back towards q = 0
}

TEST(CliSceneSimulate, BadInputNamesTheFileAndLine) {
  const std::filesystem::path file = WriteScene();
  Result r = RunCli({"simulate", file.string(), "--q0", "1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(file.string() + ": --q0: not with a scene file"));
  r = RunCli({"info", file.string(), "--floating-base"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(file.string() + ": --floating-base: not with a scene file"));
  r = RunCli({"dynamics", file.string(), "--q", "0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(file.string() + ": --q: not with a scene file"));
  const std::filesystem::path bad = TempPath(".xml");
  std::ofstream(bad) << "<scene>\n<body name='b' mass='-2'/>\n</scene>";
  r = RunCli({"simulate", bad.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "orthodyn: " + bad.string() +
                       ":2: body 'b': mass -2 is not positive (a body "
                       "needs mass > 0)\n");
}

// `info` on a scene: the loop closures told from the tree joints, and each force element's path.
TEST(CliSceneInfo, AndrewsTreeJointsLoopClosuresAndForcePaths) {
  const Result r = RunCli({"info", ORTHODYN_CLI_TEST_DIR "/../../examples/scenes/andrews.xml"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("scene: andrews ("));
  EXPECT_THAT(r.out, HasSubstr("\nbodies: 7\n"));
  EXPECT_THAT(r.out, HasSubstr("\njoints: 10 (7 tree joints, 3 others)\n"));
  EXPECT_THAT(r.out, HasSubstr("  beta: revolute, world -> b1, 5 rows, tree joint"));
  EXPECT_THAT(r.out, HasSubstr("  E2: point_on_line, b3 -> b2, 2 rows, closes a loop"));
  EXPECT_THAT(r.out, HasSubstr("  spring: compliant rows"));
  EXPECT_THAT(r.out, HasSubstr("  mom: explicit force\n"));
  EXPECT_THAT(r.out, HasSubstr("\nrows: 41 joint, 42 orthonormality (6 per body), 1 compliant\n"));
  EXPECT_THAT(r.out, HasSubstr("\nreference: published"));
}

// `dynamics` on a scene: forward dynamics at its initial state. Andrews' squeezing mechanism
// starts at rest, so its accelerations are those of the Test Set for IVP Solvers (problem
// ANDREWS, the consistent initial values: beta'' = 14222.4439199541138705911625887, Theta'' =
// -10666.8329399655854029433719415, the other five 0). The saddle-point solve of these numbers
// of order 1e4 through bodies of 4 g and lengths of 1 cm loses about 1e-12 relative.
TEST(CliSceneDynamics, AndrewsStartsWithThePublishedAccelerations) {
  const Result r = RunCli({"dynamics", ORTHODYN_CLI_TEST_DIR "/../../examples/scenes/andrews.xml"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string& json = r.out;
  EXPECT_THAT(json, HasSubstr("\"joints\": [\"beta\", \"Theta\", \"gamma\", \"delta\", \"Phi\", "
                              "\"epsilon\", \"Omega\"]"));
  const std::string key = "\"qdd\": [";
  const size_t begin = json.find(key);
  ASSERT_NE(begin, std::string::npos) << json;
  std::vector<double> qdd;
  const char* p = json.c_str() + begin + key.size();
  for (int k = 0; k < 7; ++k) {
    char* end = nullptr;
    qdd.push_back(std::strtod(p, &end));
    ASSERT_NE(end, p) << json;
    p = end + 2;  // ", "
  }
  const double beta = 14222.4439199541138705911625887, theta = -10666.8329399655854029433719415;
  EXPECT_NEAR(qdd[0], beta, 1e-9 * beta);
  EXPECT_NEAR(qdd[1], theta, 1e-9 * beta);
  for (int k = 2; k < 7; ++k) EXPECT_NEAR(qdd[static_cast<size_t>(k)], 0.0, 1e-9 * beta) << k;
}

// Issue 12: a four-bar whose loop is 1 mm apart at t = 0 runs, its initial state projected onto
// the constraints (the correction reported is about the gap: the least M-norm correction moves
// the light ends more than the whole), and the closing revolute's 3 repeated rows are named once.
TEST(CliSceneSimulate, AnInitialStateOffTheManifoldIsProjectedAndReported) {
  const Result r =
      RunCli({"simulate", ORTHODYN_CLI_TEST_DIR "/../../examples/scenes/off-manifold-four-bar.xml",
              "--duration", "0.1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out,
              HasSubstr("initial state projected onto the constraints: position correction"));
  EXPECT_THAT(r.out, HasSubstr("(max |Phi| 0.001,"));
  EXPECT_THAT(r.out, HasSubstr("redundant rows: 3 redundant constraint rows (of 20 joint rows) in "
                               "1 joint"));
  EXPECT_THAT(r.out, HasSubstr("joint 'close0' (revolute) rows 2, 3, 4, closing the loop c1 - "
                               "world - c0 - k0"));
  const size_t at = r.out.find("max position residual: ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::strtod(r.out.c_str() + at + 23, nullptr), 1e-12);
}

TEST(CliSceneSimulate, TheExampleSceneRuns) {
  const Result r = RunCli({"simulate", ORTHODYN_CLI_TEST_DIR "/../../examples/scenes/pendulum.xml",
                           "--duration", "0.1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("scene: pendulum ("));
  EXPECT_THAT(r.out, HasSubstr("steps: 100\n"));
}

}  // namespace
}  // namespace orthodyn::cli::testing
