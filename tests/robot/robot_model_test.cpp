// The URDF's visual colours: a visual's <material><color>, a top-level material it names, a mesh's own
// material colours when the URDF gives none (the visual white), the default grey for a primitive. And its
// tree: every link is reached from the one root.
#include "robot/robot_model.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

const std::string kMesh = std::string(FUSELAB_SOURCE_DIR) + "/models/pioneer3dx/meshes/chassis.obj";

std::string urdf(const std::string& visuals, const std::string& top = "") {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + top +
         "  <link name=\"base\">\n"
         "    <inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial>\n" +
         visuals + "  </link>\n</robot>\n";
}

TEST(UrdfColors, MaterialColorNamedMaterialMeshFileAndDefault) {
  const std::string text = urdf(
      "    <visual><geometry><box size=\"1 1 1\"/></geometry><material name=\"a\"><color rgba=\"0.1 0.2 0.3 1\"/></material></visual>\n"
      "    <visual><geometry><box size=\"1 1 1\"/></geometry><material name=\"blue\"/></visual>\n"
      "    <visual><geometry><mesh filename=\"" + kMesh + "\"/></geometry></visual>\n"
      "    <visual><geometry><sphere radius=\"0.1\"/></geometry></visual>\n",
      "  <material name=\"blue\"><color rgba=\"0 0 0.8 0.5\"/></material>\n");
  const RobotModel m = parse_urdf(text, "inline.urdf", {});
  const auto& v = m.links.at(0).visuals;
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].color, (Rgba{0.1f, 0.2f, 0.3f, 1.0f}));
  EXPECT_EQ(v[1].color, (Rgba{0.0f, 0.0f, 0.8f, 0.5f}));
  EXPECT_EQ(v[2].color, (Rgba{1.0f, 1.0f, 1.0f, 1.0f}));  // the renderer multiplies the file's colours by it
  EXPECT_EQ(v[3].color, (Rgba{0.7f, 0.7f, 0.7f, 1.0f}));
}

TEST(UrdfColors, AMaterialNamedButNowhereDefinedIsBadInputAtItsLine) {
  const std::string text = urdf("    <visual><geometry><box size=\"1 1 1\"/></geometry>\n      <material name=\"nowhere\"/></visual>\n");
  // line 1 XML declaration, 2 <robot>, 3 <link>, 4 <inertial>, 5 <visual>, 6 <material>
  EXPECT_INPUT_ERROR(parse_urdf(text, "inline.urdf", {}), "inline.urdf", 6, "material 'nowhere'");
}

// Three bare links a, b, c (lines 2, 3, 4) and the given joints, one a line from line 5.
std::string three_links(const std::vector<std::pair<std::string, std::string>>& parent_child) {
  std::string text = "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <link name=\"c\"/>\n";
  int k = 0;
  for (const auto& [parent, child] : parent_child)
    text += "  <joint name=\"j" + std::to_string(++k) + "\" type=\"fixed\"><parent link=\"" + parent + "\"/><child link=\"" +
            child + "\"/></joint>\n";
  return text + "</robot>\n";
}

// Each link has one parent and there is one root, yet b and c are each other's parent: a loop apart
// from the root's tree, which urdfdom accepts. FuseLab rejects it at the first link outside the tree.
TEST(UrdfTree, ALoopOfLinksApartFromTheRootIsBadInputAtItsFirstLink) {
  EXPECT_INPUT_ERROR(parse_urdf(three_links({{"b", "c"}, {"c", "b"}}), "inline.urdf", {}), "inline.urdf", 3,
                     "link 'b' is not reached from the root link 'a'");
}

TEST(UrdfTree, AChainFromTheRootIsAcceptedWhateverTheJointOrder) {
  const RobotModel m = parse_urdf(three_links({{"b", "c"}, {"a", "b"}}), "inline.urdf", {});
  EXPECT_EQ(m.root, 0);
  EXPECT_EQ(m.joints.size(), 2u);
}

}  // namespace
}  // namespace fuselab
