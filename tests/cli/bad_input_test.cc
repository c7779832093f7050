// Bad input (exit status 2): one line `orthodyn: <message>` on stderr naming the file and the
// problem, and nothing left at --out. One test per URDF defect the loader rejects (the files in
// tests/cli/bad/ are the snippets of tests/io/urdf_loader_test.cc), then the argument errors.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "run_cli.h"

namespace orthodyn::cli::testing {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// `orthodyn simulate <file> --out <tmp> <extra...>` must fail with status 2, print exactly one
// line that starts with "orthodyn: " and contains every one of `expected`, and create no file.
void ExpectBadInput(const std::string& file, const std::vector<std::string>& expected,
                    const std::vector<std::string>& extra = {},
                    const std::string& command = "simulate") {
  const std::filesystem::path out = TempPath(".csv");
  std::vector<std::string> args = {command, file};
  if (command == "simulate") {
    args.push_back("--out");
    args.push_back(out.string());
  }
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = RunCli(args);
  EXPECT_EQ(r.status, 2) << r.err;
  const std::vector<std::string> lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << "stderr:\n" << r.err;
  EXPECT_THAT(lines[0], StartsWith("orthodyn: "));
  for (const std::string& e : expected) EXPECT_THAT(lines[0], HasSubstr(e));
  EXPECT_FALSE(std::filesystem::exists(out)) << out << " was left behind";
  EXPECT_EQ(r.out, "") << "nothing on stdout for bad input";
}

std::string Bad(const char* name) { return (kBad / name).string(); }

TEST(CliBadUrdf, MissingFile) {
  const std::string file = (kBad / "no_such_robot.urdf").string();
  ExpectBadInput(file, {file, "cannot be read"});
}

TEST(CliBadUrdf, MalformedXml) {
  ExpectBadInput(Bad("malformed_xml.urdf"), {Bad("malformed_xml.urdf") + ":3:", "malformed XML"});
}

TEST(CliBadUrdf, UnknownJointType) {
  ExpectBadInput(Bad("unknown_joint_type.urdf"),
                 {Bad("unknown_joint_type.urdf"), "joint 'g1'", "no known type [gear]"});
}

TEST(CliBadUrdf, NegativeMass) {
  ExpectBadInput(Bad("negative_mass.urdf"),
                 {Bad("negative_mass.urdf"), "link 'arm'", "mass must be positive"});
}

TEST(CliBadUrdf, NegativePrincipalMoment) {
  // a triangle-inequality violation is only a warning (tests/cli/data/triangle_warning.urdf);
  // the loader rejects a negative principal moment
  ExpectBadInput(
      Bad("negative_principal_moment.urdf"),
      {Bad("negative_principal_moment.urdf") + ":4: link 'arm'", "negative principal moment"});
}

TEST(CliBadUrdf, MergedBodyThatIsStillNonPhysical) {
  // the plate's own inertia is not physical, and merging it into the torso does not make up for it
  const std::string file = Bad("nonphysical_merged_body.urdf");
  ExpectBadInput(file,
                 {file + ":4: link 'torso': body 'torso', merged from links 'torso', 'plate' "
                         "across fixed joints, is not physical: inertia has a negative principal "
                         "moment"},
                 {}, "info");
}

TEST(CliBadUrdf, MassTooLargeToComputeWith) {
  // mass 1e308 is finite, but m·g is not: the load fails before any energy could print nan
  const std::string file = Bad("huge_mass.urdf");
  ExpectBadInput(file, {file + ":4: link 'arm': mass 1e+308 kg is too large to compute with"});
  ExpectBadInput(file, {file + ":4: link 'arm'"}, {}, "info");
}

TEST(CliBadUrdf, JointCycle) {
  ExpectBadInput(Bad("joint_cycle.urdf"),
                 {Bad("joint_cycle.urdf"), "'j2'", "'j3'", "form a cycle"});
}

TEST(CliBadUrdf, TwoRoots) {
  ExpectBadInput(Bad("two_roots.urdf"), {Bad("two_roots.urdf"), "Two root links found"});
}

TEST(CliBadUrdf, MimicNamingAnUnknownJoint) {
  ExpectBadInput(Bad("mimic_unknown_joint.urdf"),
                 {Bad("mimic_unknown_joint.urdf"), "joint 'j2'", "unknown joint 'elbwo'"});
}

TEST(CliBadUrdf, NanInAnOrigin) {
  ExpectBadInput(Bad("nan_in_origin.urdf"), {Bad("nan_in_origin.urdf"), "joint 'j'", "[nan]"});
}

TEST(CliBadUrdf, InfoAndDynamicsReportTheSameWay) {
  ExpectBadInput(Bad("two_roots.urdf"), {Bad("two_roots.urdf"), "Two root links found"}, {},
                 "info");
  ExpectBadInput(Bad("negative_mass.urdf"), {Bad("negative_mass.urdf"), "mass must be positive"},
                 {"--q", "0", "--v", "0", "--tau", "0"}, "dynamics");
}

// --q, --v and --tau are optional on the command line (a scene gives its own state) but required
// for a URDF.
TEST(CliBadUrdf, DynamicsOfAUrdfNeedsTheState) {
  const std::string file = (kData / "triangle_warning.urdf").string();
  ExpectBadInput(file, {file, "--v is required for a URDF"}, {"--q", "0", "--tau", "0"},
                 "dynamics");
}

// ------------------------------------------------------------------------------------------------
// bad arguments

class CliBadArguments : public ::testing::Test {
 protected:
  void SetUp() override { ORTHODYN_REQUIRE_SHARED_ROBOTS(); }
  const std::string ur5 = (kRobots / "ur5_robot.urdf").string();
  const std::string solo = (kRobots / "solo12.urdf").string();
};

TEST_F(CliBadArguments, WrongCountNamesTheFlagAndBothCounts) {
  ExpectBadInput(ur5, {ur5, "--q0", "expected 6 numbers", "got 5"}, {"--q0", "1 2 3 4 5"});
  ExpectBadInput(ur5, {ur5, "--v0", "expected 6 numbers", "got 7"}, {"--v0", "1,2,3,4,5,6,7"});
  ExpectBadInput(ur5, {ur5, "--tau", "expected 6 numbers", "got 1"},
                 {"--q", "0 0 0 0 0 0", "--v", "0 0 0 0 0 0", "--tau", "1"}, "dynamics");
}

TEST_F(CliBadArguments, NotANumber) {
  ExpectBadInput(ur5, {ur5, "--q0", "'x' is not a number"}, {"--q0", "0 0 x 0 0 0"});
  ExpectBadInput(ur5, {ur5, "--q0", "not a finite number"}, {"--q0", "0 0 nan 0 0 0"});
  ExpectBadInput(ur5, {ur5, "--q0", "empty entry"}, {"--q0", "0,0,,0,0,0"});
}

TEST_F(CliBadArguments, BaseStateNeedsAFloatingBase) {
  ExpectBadInput(ur5, {ur5, "--base-pose", "without --floating-base"},
                 {"--base-pose", "0 0 1 0 0 0"});
  ExpectBadInput(ur5, {ur5, "--base-twist", "without --floating-base"},
                 {"--base-twist", "0 0 0 0 0 0"});
}

TEST_F(CliBadArguments, BasePoseFormats) {
  ExpectBadInput(solo, {solo, "--base-pose", "expected 6 numbers", "or 12", "got 7"},
                 {"--floating-base", "--base-pose", "1 2 3 4 5 6 7"});
  // a reflection, and a matrix that is not orthonormal
  ExpectBadInput(solo, {solo, "--base-pose", "not a proper rotation"},
                 {"--floating-base", "--base-pose", "0 0 0  1 0 0  0 1 0  0 0 -1"});
  ExpectBadInput(solo, {solo, "--base-pose", "not a proper rotation"},
                 {"--floating-base", "--base-pose", "0 0 0  1 0 0  0 1.1 0  0 0 1"});
  ExpectBadInput(solo, {solo, "--base-twist", "expected 6 numbers", "got 3"},
                 {"--floating-base", "--base-twist", "0 0 1"});
}

TEST_F(CliBadArguments, BaseStateOnARobotWhoseRootStaysWelded) {
  // ur5's root link is named "world": --floating-base cannot free it
  ExpectBadInput(ur5, {ur5, "no floating base", "world"},
                 {"--floating-base", "--base-pose", "0 0 1 0 0 0"});
}

TEST_F(CliBadArguments, SimulateOptions) {
  ExpectBadInput(ur5, {"--integrator", "unknown integrator 'euler'", "available: rattle"},
                 {"--integrator", "euler"});
  ExpectBadInput(ur5, {"--dt", "positive"}, {"--dt", "-1e-3"});
  ExpectBadInput(ur5, {"--duration", "positive"}, {"--duration", "0"});
  ExpectBadInput(ur5, {"--dt", "longer than --duration"}, {"--dt", "2"});
  ExpectBadInput(ur5, {"--dt"}, {"--dt", "abc"});  // CLI11's own conversion error
  ExpectBadInput(ur5, {"--bogus"}, {"--bogus"});   // and its unknown-option error
}

TEST_F(CliBadArguments, BatchAndThreadsAreWholeNumbersOfAtLeastOne) {
  for (const char* flag : {"--batch", "--threads"}) {
    for (const char* value : {"0", "-3", "2.5", "abc"}) {
      ExpectBadInput(ur5, {std::string(flag) + ": ", std::string("'") + value + "'"},
                     {flag, value});
    }
  }
  ExpectBadInput(ur5, {"--batch: must be at least 1"}, {"--batch", "0"});
  ExpectBadInput(ur5, {"--threads: too large"}, {"--threads", "99999999999"});
}

// --out writes one trajectory; a batch has many, and writing only one of them would be a guess
TEST_F(CliBadArguments, OutIsNotForABatch) {
  ExpectBadInput(ur5, {"--out: not with --batch 2", "--batch 1"}, {"--batch", "2"});
}

TEST_F(CliBadArguments, UnwritableOut) {
  const Result r =
      RunCli({"simulate", ur5, "--duration", "0.01", "--out", "/nonexistent/dir/t.csv"});
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_THAT(r.err, AllOf(HasSubstr("/nonexistent/dir/t.csv"), HasSubstr("cannot open")));
}

TEST(CliUsage, NoCommandAndMissingArguments) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{}, {"simulate"}, {"dynamics", "x.urdf"}, {"frobnicate"}}) {
    const Result r = RunCli(args);
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_THAT(r.err, StartsWith("orthodyn: "));
  }
}

TEST(CliUsage, HelpDocumentsTheFormats) {
  const Result top = RunCli({"--help"});
  EXPECT_EQ(top.status, 0);
  EXPECT_THAT(top.out, AllOf(HasSubstr("info"), HasSubstr("simulate"), HasSubstr("dynamics"),
                             HasSubstr("Exit status")));
  const Result simulate = RunCli({"simulate", "--help"});
  EXPECT_EQ(simulate.status, 0);
  EXPECT_THAT(simulate.out,
              AllOf(HasSubstr("--base-pose"), HasSubstr("roll pitch yaw"), HasSubstr("R00"),
                    HasSubstr("wx wy wz vx vy vz"), HasSubstr("--integrator")));
  EXPECT_EQ(RunCli({"dynamics", "--help"}).status, 0);
  EXPECT_EQ(RunCli({"info", "--help"}).status, 0);
}

}  // namespace
}  // namespace orthodyn::cli::testing
