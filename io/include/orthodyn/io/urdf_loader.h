#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/model.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class JointRegistry;

/// How a URDF becomes a Model.
struct UrdfOptions {
  /// False (the default): the root link is welded to the world, so it and every link fixed to it
  /// are part of the world (frames on kWorld, no unknowns). True: the root link's body (the root
  /// merged with the links fixed to it) becomes a free body, unless it has no mass or the root link
  /// is named "world" (the ROS/Gazebo idiom, also Drake's rule, for "this is the world"); then it
  /// is welded and left_out says why.
  bool floating_base = false;
  /// True (the default): links joined by fixed joints are merged into one body (DESIGN §6), the
  /// merged links kept as frames. False: a link with mass joined by a fixed joint becomes its own
  /// body, welded to its parent by a "fixed" joint — except where no second body can exist: a
  /// massless link is always merged, a link fixed to a parent that has no mass yet is merged into
  /// it, and everything fixed to the world is part of the world.
  bool merge_fixed = true;
  /// Gravity set by LoadUrdfFile / LoadUrdfString (URDF does not say). AddUrdf* leave the builder's
  /// gravity alone.
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  /// How <dynamics damping> enters (force_element.h): compliant rows by default, stable however
  /// light the link; kExplicit evaluates it as a force (exact in forward dynamics, cheaper for
  /// RATTLE when h·d/m is small, unstable when it is not).
  ForcePath damping = ForcePath::kCompliant;
  /// The world pose of the root link's frame when it is welded to the world (a fixed base): the
  /// links welded to it and the joints on them are placed by it (a scene's <include xyz rpy>). A
  /// free root's pose is its state's instead.
  Mat34 root_pose = Mat34::Identity();
};

/// A URDF link kept as a named frame F rigidly attached to a body B (or to the world, kWorld):
/// its pose in the body frame is X_BF = [R_BF | p_BoFo_B]. Every link of the file that is not left
/// out has one; the link that defines a body has X_BF = identity.
struct UrdfFrame {
  std::string name;                ///< the URDF link name
  BodyIndex body = kWorld;         ///< the body it is rigidly attached to; kWorld for the world
  Mat34 X_BF = Mat34::Identity();  ///< its pose in that body's frame
};

/// A URDF <mimic> element: q_follower = multiplier · q_leader + offset (positions; for velocities
/// v_follower = multiplier · v_leader).
struct UrdfMimic {
  std::string follower, leader;
  double multiplier = 1.0, offset = 0.0;
  JointIndex follower_joint, leader_joint;  ///< the two model joints
  /// The CoordinateCoupling (orthodyn/joints/coordinate_coupling.h, registry type "coupling")
  /// that imposes it as a constraint row.
  JointIndex coupling;
};

/// What the loader learned about a URDF besides the Model itself: names, the order of the
/// movable joints, frames, couplings, and what was left out.
///
/// Joint order. "URDF order" is the order of the <joint> elements in the file. `joint_names` and
/// `joints` list the movable joints (revolute, continuous, prismatic, planar) in that order, mimic
/// followers excluded (their positions follow from their leaders'). A revolute, continuous or
/// prismatic joint has one coordinate; a planar joint three, (q1, q2, θ) of the convention table in
/// core/joint.h. UrdfJointMap (orthodyn/io/urdf_coordinates.h) maps q, v, τ in this order to the
/// order of a JointSpace over the model and back.
///
/// Model joints. revolute → registry "revolute" (limits in JointSpec lower, upper, effort_limit,
/// velocity_limit), continuous → "revolute" (effort and velocity limits only), prismatic →
/// "prismatic" (with limits), planar → "planar" (axis = the URDF axis, the plane's normal), fixed →
/// merged (or "fixed" with merge_fixed = false), floating → no joint: the child is a free body. The
/// joint frame J is the URDF joint frame, i.e. the child link frame at q = 0: X_PJ = X_BP · [R(rpy)
/// | xyz] on the parent body B (which carries the parent link P at X_BP), X_CJ = identity (the
/// child link defines its body), axis = the URDF axis. JointSpec::source is the file and the line
/// of the <joint> element, so joint messages read "robot.urdf:42: joint 'elbow'".
///
/// <dynamics damping="d"> (d > 0) becomes JointSpringDamper(name + ".damping", joint, 0, d, 0):
/// the generalized force −d v. friction is recorded here and in left_out, not simulated.
///
/// Massless links (no <inertial>, or mass 0). Attached by a fixed joint, they are merged into
/// their parent (frames of its body). A link that is massless after merging and whose whole
/// subtree is massless (a sensor at the end of a chain) is left out together with the joints that
/// move it — a joint that moves nothing has no dynamics — and left_out says so. A massless link
/// that is moved by a joint and carries a moving joint with mass below it has no body that could
/// hold the second joint without making the mass matrix singular: that is a UrdfError naming the
/// link. (Pinocchio accepts such links when the composite inertia below is enough; orthodyn's
/// maximal coordinates need every body to have mass, and a clear error beats a singular matrix at
/// run time.)
///
/// Inertias. What is simulated must be physical; what is only written need not be. Each link's
/// <inertial> is checked first: a non-finite number, a negative mass, or numbers too large to
/// compute with (Body::kMaxMagnitude: mass 1e308 makes m·g infinite) is a UrdfError naming the
/// link. Its principal moments are then judged after merging: a body built from one link with mass
/// must have no negative principal moment (beyond round-off, PrincipalMoments), else a UrdfError
/// naming the link; a body merged from several links must be physical as a whole, else a UrdfError
/// naming the body and its links; a link that is not physical on its own (a negative moment, the
/// triangle inequality violated) but merged into a physical body or welded to the world gets a
/// warning naming it. Public files contain such links: a 10 g antenna with moments (-3.5e-8,
/// 3.5e-8, 9.1e-8) kg m², a head whose moments are round-off of zero.
///
/// Free bodies. A floating joint, and the root with UrdfOptions::floating_base, leave a body with
/// no tree joint. The JointSpace view (core/joint_space.h) requires every body to be placed by a
/// tree joint, so it does not apply to such a model (its constructor throws ModelError naming the
/// body); place free bodies with State::SetBody. has_joint_space() tells which case applies.
///
/// Mimic. Each <mimic> is recorded in `mimics` and imposed by a "coupling" joint, a one-row
/// constraint q_f − m q_l − o = 0 on the (3 or 4) bodies of the two joints, so the follower moves
/// with its leader. Followers stay tree joints of the model (they place their bodies); UrdfJointMap
/// computes their coordinates from the leaders'.
struct ORTHODYN_EXPORT UrdfInfo {
  std::string robot_name;  ///< <robot name>
  std::string source;      ///< the file as given, or the name passed to LoadUrdfString
  /// Movable joints in URDF order, mimic followers excluded, and their model joints.
  std::vector<std::string> joint_names;
  std::vector<JointIndex> joints;
  /// URDF <dynamics friction> per entry of `joint_names` (0 when absent): recorded, not simulated.
  std::vector<double> friction;
  /// Every link that is not left out, in URDF document order.
  std::vector<UrdfFrame> frames;
  /// In URDF order of the followers.
  std::vector<UrdfMimic> mimics;
  /// Bodies without a tree joint: the floating base, children of floating joints.
  std::vector<BodyIndex> free_bodies;
  /// The links welded to the world (a fixed base's root and the links fixed to it): their mass and
  /// centre of mass (world). They are not simulated, but they are part of the robot.
  double world_mass = 0.0;
  Vec3 world_com = Vec3::Zero();
  /// What the model does not contain and why, one sentence each: merged fixed joints, joint
  /// friction, left-out massless links and their joints, floating joints, an ignored floating_base.
  std::vector<std::string> left_out;
  /// Non-fatal findings: urdfdom's warnings, the model's body warnings (e.g. an inertia that
  /// violates the triangle inequality), non-physical links that are not simulated as they are
  /// written (merged or welded to the world), each prefixed with the file and, for an element, its
  /// line ("robot.urdf:12: link 'antenna': ...").
  std::vector<std::string> warnings;

  /// The frame of a URDF link, or null.
  const UrdfFrame* FindFrame(std::string_view link) const;
  /// True when every body has a tree joint, so that JointSpace(model) can be built.
  bool has_joint_space() const { return free_bodies.empty(); }
};

/// A URDF loaded into an immutable Model.
///
/// @code
///   const JointRegistry registry = JointRegistry::WithBuiltins();
///   const UrdfModel robot = LoadUrdfFile("ur5_robot.urdf", registry);
///   const JointSpace space(robot.model);
///   const UrdfJointMap map(robot, space);
///   State s(robot.model);
///   space.SetState(map.ToSpacePositions(q), map.ToSpaceVelocities(v), &s);
/// @endcode
struct ORTHODYN_EXPORT UrdfModel : UrdfInfo {
  UrdfModel(Model built, UrdfInfo info);
  Model model;
};

/// Reads and loads a URDF file.
/// @throws UrdfError `file:line: element 'name': problem` (line of the <link> or <joint> element
///   at fault; `file:row:col:` for malformed XML) for anything the file cannot be read for,
///   urdfdom rejects (its messages quoted), or orthodyn cannot simulate (see UrdfInfo).
ORTHODYN_EXPORT UrdfModel LoadUrdfFile(const std::filesystem::path& path,
                                       const JointRegistry& registry,
                                       const UrdfOptions& options = {});

/// Loads URDF text; `source_name` stands for the file in messages and UrdfInfo::source.
/// @throws UrdfError as LoadUrdfFile.
ORTHODYN_EXPORT UrdfModel LoadUrdfString(const std::string& xml, const JointRegistry& registry,
                                         const UrdfOptions& options = {},
                                         std::string_view source_name = "<string>");

/// Adds a URDF's bodies, joints and dampers to an existing builder (for a scene that adds more).
/// Body and joint names must not clash with what the builder holds. Gravity is not touched.
/// @throws UrdfError as LoadUrdfFile, also for a name clash with the builder's contents.
ORTHODYN_EXPORT UrdfInfo AddUrdfFile(const std::filesystem::path& path,
                                     const JointRegistry& registry, const UrdfOptions& options,
                                     ModelBuilder* builder);
ORTHODYN_EXPORT UrdfInfo AddUrdfString(const std::string& xml, const JointRegistry& registry,
                                       const UrdfOptions& options, std::string_view source_name,
                                       ModelBuilder* builder);

}  // namespace orthodyn
