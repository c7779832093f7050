#include "orthodyn/core/model.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <stdexcept>

#include "bound_joint_input.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/state.h"

namespace orthodyn {
namespace {

// True when some joint or compliant row depends on how particle b is turned: at a generic
// configuration (every body turned and placed apart, so that no row degenerates as a distance
// between coincident points does), a rotation of b changes the row.
bool AnyRowTurns(const Model& model, BodyIndex b) {
  State generic(model);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const double s = 0.1 * i;
    generic.X(BodyIndex(i)).leftCols<3>() = ExpSkew(Vec3(0.3 + s, -0.7 + 0.5 * s, 1.1 - 0.3 * s));
    generic.X(BodyIndex(i)).col(3) = Vec3(0.1 + 2.0 * s, -0.3 + s, 0.5 - 0.7 * s);
  }
  const int groups = model.num_joints() + model.num_compliant_groups();
  for (int g = 0; g < groups; ++g) {
    const Joint& rows = model.row_group(g);
    for (int k = 0; k < rows.num_bodies(); ++k) {
      if (rows.bodies()[static_cast<size_t>(k)] != b) continue;
      const internal::BoundInput bound(rows, generic);
      Eigen::MatrixXd G(rows.num_rows(), kBodyCoords * rows.num_bodies());
      rows.CalcJacobian(bound.in, G);
      const double scale = 1.0 + G.cwiseAbs().maxCoeff();
      const Mat3 R = generic.R(b);
      for (int axis = 0; axis < 3; ++axis) {
        const Mat3 turn = R * Skew(Vec3::Unit(axis));  // Ṙ = R j(e) for a turn about body axis e
        const Eigen::VectorXd change = G.middleCols<9>(kBodyCoords * k) *
                                       Eigen::Map<const Eigen::Matrix<double, 9, 1>>(turn.data());
        if (change.cwiseAbs().maxCoeff() > 1e-12 * scale) return true;
      }
    }
  }
  return false;
}

}  // namespace

Model::Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

void Model::ThrowBodyIndexOutOfRange(int b) const {
  throw std::out_of_range(fmt::format(
      "Model::body(): body index {} is out of range: the model has {} bodies (0 to {}){}", b,
      num_bodies(), num_bodies() - 1,
      b == kWorld.value() ? "; kWorld is not a body, test for it before asking for a body" : ""));
}

void Model::ThrowJointIndexOutOfRange(int j) const {
  throw std::out_of_range(fmt::format(
      "Model::joint(): joint index {} is out of range: the model has {} joints (0 to {})", j,
      num_joints(), num_joints() - 1));
}

std::optional<BodyIndex> Model::FindBody(std::string_view name) const {
  const auto it = body_by_name_.find(std::string(name));
  if (it == body_by_name_.end()) return std::nullopt;
  return BodyIndex(it->second);
}

std::optional<JointIndex> Model::FindJoint(std::string_view name) const {
  const auto it = joint_by_name_.find(std::string(name));
  if (it == joint_by_name_.end()) return std::nullopt;
  return JointIndex(it->second);
}

std::string Model::BodyLabel(BodyIndex b) const {
  if (b == kWorld) return "world";
  return fmt::format("body '{}'", body(b).name());
}

std::string Model::RowGroupLabel(int g) const {
  if (g < num_joints()) return fmt::format("joint '{}'", joint(JointIndex(g)).name());
  return fmt::format("force element '{}'", compliant_group(g - num_joints()).name());
}

ModelBuilder::ModelBuilder() : model_(new Model()) {}
ModelBuilder::~ModelBuilder() = default;

std::optional<BodyIndex> ModelBuilder::FindBody(std::string_view name) const {
  return model_->FindBody(name);
}

std::optional<JointIndex> ModelBuilder::FindJoint(std::string_view name) const {
  return model_->FindJoint(name);
}

int ModelBuilder::num_bodies() const { return model_->num_bodies(); }
int ModelBuilder::num_joints() const { return model_->num_joints(); }
const Body& ModelBuilder::body(BodyIndex b) const { return model_->body(b); }
const Joint& ModelBuilder::joint(JointIndex j) const { return model_->joint(j); }

BodyIndex ModelBuilder::AddBody(Body body) {
  if (model_->FindBody(body.name())) {
    throw ModelError(fmt::format(
        "ModelBuilder::AddBody(): body '{}': a body of that name exists already", body.name()));
  }
  for (const std::string& w : body.warnings()) model_->warnings_.push_back(w);
  model_->body_by_name_.emplace(body.name(), model_->num_bodies());
  model_->bodies_.push_back(std::move(body));
  return BodyIndex(model_->num_bodies() - 1);
}

JointIndex ModelBuilder::AddJoint(std::unique_ptr<Joint> joint) {
  ORTHODYN_DEMAND(joint != nullptr);
  const std::string where =
      joint->spec().source.empty() ? "ModelBuilder::AddJoint()" : joint->spec().source;
  if (model_->FindJoint(joint->name())) {
    throw ModelError(
        fmt::format("{}: joint '{}': a joint of that name exists already", where, joint->name()));
  }
  const std::vector<BodyIndex>& bodies = joint->bodies();
  for (size_t k = 0; k < bodies.size(); ++k) {
    const BodyIndex b = bodies[k];
    if (b != kWorld && (!b.is_valid() || b.value() >= model_->num_bodies())) {
      throw ModelError(
          fmt::format("{}: joint '{}': unknown body index {} (the model has {} bodies)", where,
                      joint->name(), b.value(), model_->num_bodies()));
    }
    for (size_t l = 0; l < k; ++l) {
      if (bodies[l] == b) {
        throw ModelError(fmt::format("{}: joint '{}': connects {} to itself", where, joint->name(),
                                     model_->BodyLabel(b)));
      }
    }
  }
  model_->joint_by_name_.emplace(joint->name(), model_->num_joints());
  model_->row_offsets_.push_back(model_->num_joint_rows_);
  model_->num_joint_rows_ += joint->num_rows();
  if (joint->num_positions() > 0) {
    joint->position_slot_ = model_->num_joint_positions_;
    model_->num_joint_positions_ += joint->num_positions();
  }
  model_->joints_.push_back(std::move(joint));
  return JointIndex(model_->num_joints() - 1);
}

void ModelBuilder::AddForceElement(std::unique_ptr<ForceElement> element) {
  ORTHODYN_DEMAND(element != nullptr);
  model_->forces_.push_back(std::move(element));
}

void ModelBuilder::SetGravity(const Vec3& g) {
  if (!g.allFinite()) {
    throw ModelError(fmt::format("ModelBuilder::SetGravity(): gravity is not finite (got [{}])",
                                 fmt::streamed(g.transpose())));
  }
  auto& forces = model_->forces_;
  forces.erase(std::remove_if(forces.begin(), forces.end(),
                              [](const auto& f) { return dynamic_cast<Gravity*>(f.get()); }),
               forces.end());
  model_->gravity_ = g;
  if (!g.isZero(0.0)) forces.push_back(std::make_unique<Gravity>(g));
}

Model ModelBuilder::Build() && {
  if (model_->bodies_.empty()) throw ModelError("ModelBuilder::Build(): the model has no bodies");
  for (const auto& element : model_->forces_) element->CheckModel(*model_);
  Model& model = *model_;
  model.compliant_element_.assign(model.forces_.size(), false);
  int offset = model.num_joint_rows_;
  for (size_t i = 0; i < model.forces_.size(); ++i) {
    std::unique_ptr<CompliantRows> rows = model.forces_[i]->MakeCompliantRows(model);
    if (rows == nullptr) continue;
    model.compliant_element_[i] = true;
    model.compliant_offsets_.push_back(offset);
    offset += rows->num_rows();
    model.compliant_.push_back(std::move(rows));
  }
  model.num_compliant_rows_ = offset - model.num_joint_rows_;
  for (int b = 0; b < model.num_bodies(); ++b) {
    Body& body = model.bodies_[static_cast<size_t>(b)];
    if (body.is_particle() && !AnyRowTurns(model, BodyIndex(b))) body.LetTurnFreely();
  }
  // The builder grew the arrays by doubling; a Model is never added to, so their slack (up to
  // what they hold) goes now.
  model.bodies_.shrink_to_fit();
  model.joints_.shrink_to_fit();
  Model built = std::move(*model_);
  model_.reset(new Model());
  return built;
}

}  // namespace orthodyn
