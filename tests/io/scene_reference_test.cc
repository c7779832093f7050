// <reference> in the scene file (io/include/orthodyn/io/scene_reference.h): each kind read into
// SceneReference, and each error with file:line and the element.

#include "orthodyn/io/scene_reference.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "orthodyn/io/scene.h"
#include "orthodyn/joints/registry.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

Scene LoadReferenceScene(const std::string& reference) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  // Line 1 <scene>, the hinge and the bob on lines 2-6, the reference from line 7.
  const std::string xml =
      "<scene name='s'>\n"
      "<body name='bob' mass='1' xyz='-1 0 0'><inertia ixx='1' iyy='2' izz='3'/></body>\n"
      "<body name='arm' mass='1'><inertia com='0 0 -0.5' ixx='0.1' iyy='0.1' izz='0.01'/></body>\n"
      "<joint name='hinge' type='revolute' parent='world' child='arm' axis='0 1 0'/>\n"
      "<joint name='link' type='distance' parent='world' child='bob'><param name='length' "
      "value='1'/></joint>\n"
      "<duration value='3'/>\n" +
      reference + "\n</scene>";
  return LoadSceneString(xml, registry, "ref.xml");
}

void ExpectReferenceError(const std::string& reference, const std::string& start,
                          const std::string& part) {
  try {
    LoadReferenceScene(reference);
    ADD_FAILURE() << "no exception for\n" << reference;
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), StartsWith(start));
    EXPECT_THAT(e.what(), HasSubstr(part));
  }
}

TEST(SceneReference, ReadsEachKind) {
  EXPECT_EQ(LoadReferenceScene("").reference.kind, SceneReferenceKind::kNone);

  const Scene published = LoadReferenceScene(
      "<reference kind='published' error='relative' source='a paper' measure='how'>\n"
      "  <cpu integrator='RADAU5' seconds='0.5' error='1e-7'/>\n"
      "  <value t='2' joint='hinge' q='0.25'/>\n"
      "  <value t='1' body='bob' point='0 0 0.1' position='1 2 3'/>\n"
      "  <value t='2' body='arm' axis='z' omega='-4'/>\n"
      "</reference>");
  const SceneReference& p = published.reference;
  EXPECT_EQ(p.kind, SceneReferenceKind::kPublished);
  EXPECT_TRUE(p.relative);
  EXPECT_EQ(p.source, "a paper");
  EXPECT_EQ(p.measure, "how");
  ASSERT_EQ(p.cpu.size(), 1u);
  EXPECT_EQ(p.cpu[0].integrator, "RADAU5");
  EXPECT_EQ(p.cpu[0].seconds, 0.5);
  EXPECT_EQ(p.cpu[0].error, 1e-7);
  EXPECT_EQ(p.times, (std::vector<double>{1.0, 2.0}));  // sorted, each once
  ASSERT_EQ(p.values.size(), 3u);
  EXPECT_EQ(p.values[0].quantity, ReferenceValue::Quantity::kJointPosition);
  EXPECT_EQ(p.values[0].value(0), 0.25);
  EXPECT_EQ(p.values[1].quantity, ReferenceValue::Quantity::kPointPosition);
  EXPECT_EQ(p.values[1].point, Vec3(0, 0, 0.1));
  EXPECT_EQ(p.values[1].value.size(), 3);
  EXPECT_EQ(p.values[2].quantity, ReferenceValue::Quantity::kAngularVelocity);
  EXPECT_EQ(p.values[2].axis, 2);

  const Scene exact = LoadReferenceScene(
      "<reference kind='exact' solution='simple-pendulum' body='bob' pivot='0 0 0' times='1 3' "
      "source='s' measure='m'/>");
  EXPECT_EQ(exact.reference.kind, SceneReferenceKind::kExact);
  EXPECT_EQ(exact.reference.solution, ExactSolution::kSimplePendulum);
  EXPECT_EQ(exact.reference.times, (std::vector<double>{1.0, 3.0}));

  const Scene self = LoadReferenceScene(
      "<reference kind='self' times='3' source='Self-reference' measure='m'>"
      "<self name='dopri5' h='1e-4' rtol='1e-12' atol='1e-14'/></reference>");
  EXPECT_EQ(self.reference.kind, SceneReferenceKind::kSelf);
  EXPECT_EQ(self.reference.self.name, "dopri5");
  EXPECT_EQ(self.reference.self.options.rtol, 1e-12);
}

TEST(SceneReference, ErrorsNameTheFileLineAndElement) {
  const std::string sm = " source='s' measure='m'";
  ExpectReferenceError("<reference kind='guess'" + sm + "/>", "ref.xml:7: <reference>:",
                       "attribute 'kind' = 'guess': expected exact, published or self");
  ExpectReferenceError("<reference kind='self' times='1'/>",
                       "ref.xml:7: <reference>:", "missing required attribute 'source'");
  ExpectReferenceError(
      "<reference kind='exact' solution='spinning-top' body='bob' times='1'" + sm + "/>",
      "ref.xml:7: <reference>:", "unknown solution 'spinning-top'");
  ExpectReferenceError(
      "<reference kind='exact' solution='torque-free-body' body='nobody' "
      "times='1'" +
          sm + "/>",
      "ref.xml:7: <reference>:", "unknown body 'nobody'");
  ExpectReferenceError(
      "<reference kind='exact' solution='symmetric-top' body='bob' times='1'" + sm + "/>",
      "ref.xml:7: <reference>:", "a symmetric top needs ixx = iyy");
  ExpectReferenceError(
      "<reference kind='exact' solution='torque-free-body' body='bob' "
      "times='2 1'" +
          sm + "/>",
      "ref.xml:7: <reference>:", "measurement times must increase: 1 after 2");
  ExpectReferenceError(
      "<reference kind='exact' solution='torque-free-body' body='bob' "
      "times='4'" +
          sm + "/>",
      "ref.xml:7: <reference>:", "measurement time 4 is not in (0, duration = 3]");
  ExpectReferenceError(
      "<reference kind='exact' solution='torque-free-body' body='bob' "
      "times='x'" +
          sm + "/>",
      "ref.xml:7: <reference>:", "'x' is not a finite number");
  ExpectReferenceError("<reference kind='published'" + sm +
                           ">\n<value t='1' joint='link' q='1'/>"
                           "</reference>",
                       "ref.xml:8: <value>:", "joint 'link' is not a tree joint");
  ExpectReferenceError(
      "<reference kind='published'" + sm + ">\n<value t='1' joint='hinge' q='1 2'/></reference>",
      "ref.xml:8: <value>:", "joint 'hinge' has 1 positions, got 2 numbers");
  ExpectReferenceError("<reference kind='published'" + sm +
                           ">\n<value t='1' body='arm' axis='w' omega='1'/></reference>",
                       "ref.xml:8: <value>:", "attribute 'axis' = 'w': expected x, y or z");
  ExpectReferenceError("<reference kind='published'" + sm + "/>", "ref.xml:7: <reference>:",
                       "a published reference needs at least one <value>");
  ExpectReferenceError("<reference kind='self' times='1'" + sm + "/>",
                       "ref.xml:7: <reference>:", "a self reference needs exactly one <self>");
  ExpectReferenceError(
      "<reference kind='self' times='1'" + sm + ">\n<self name='euler'/></reference>",
      "ref.xml:8: self 'euler':", "unknown integrator 'euler'");
  ExpectReferenceError(
      "<reference kind='exact' solution='simple-pendulum' body='arm' "
      "pivot='0 0 0' times='1'" +
          sm + "/>",
      "ref.xml:7: <reference>:", "simple-pendulum: the point starts at the pivot");
}

}  // namespace
}  // namespace orthodyn
