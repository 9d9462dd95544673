// The hand in Bullet 3.24 (double precision) as a btMultiBody with a fixed base, one link per
// body, from the same HandModel as ours. What keeps it the same model: docs/hands.md, "The hand
// in Bullet".
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hand_engine.h"

static_assert(sizeof(btScalar) == sizeof(double),
              "Bullet must be built with BT_USE_DOUBLE_PRECISION (pkg-config bullet-float64)");

namespace lifeline::hand_engines {
namespace {

btVector3 bt(const hd::Vec3& v) {
  return btVector3(v.x(), v.y(), v.z());
}
hd::Vec3 ours(const btVector3& v) {
  return hd::Vec3(v.x(), v.y(), v.z());
}
btMatrix3x3 bt_matrix(const hd::Mat3& r) {
  return btMatrix3x3(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1),
                     r(2, 2));
}
btQuaternion bt_rotation(const hd::Mat3& r) {
  const Eigen::Quaterniond q(r);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

bool is_coordinate_axis(const hd::Vec3& a) {
  return a.cwiseAbs().maxCoeff() == 1.0 && a.cwiseAbs().sum() == 1.0;
}

// Whether joint i's armature can be an inertia on its link (see the header comment): massless,
// revolute, its axis a coordinate axis of the link frame, and the parent's angular velocity
// always perpendicular to it (the parent is reached through prismatic joints only, or is
// itself revolute about an axis perpendicular to i's and reached through prismatic joints).
bool armature_as_link_inertia(const hd::HandModel& model, int i) {
  const hd::Body& b = model.body(i);
  if (b.joint != hd::JointType::revolute || b.mass != 0.0 || !is_coordinate_axis(b.axis)) {
    return false;
  }
  int revolute_ancestors = 0;
  for (int j = model.parent(i); j != hd::kTorso; j = model.parent(j)) {
    if (model.body(j).joint == hd::JointType::revolute) ++revolute_ancestors;
  }
  if (revolute_ancestors == 0) return true;
  const int parent = model.parent(i);
  if (revolute_ancestors > 1 || model.body(parent).joint != hd::JointType::revolute) return false;
  // The parent's axis in i's joint frame; rotating about i's axis keeps it perpendicular.
  const hd::Vec3 parent_axis = model.body(i).placement.rotation * model.body(parent).axis;
  return std::abs(parent_axis.dot(b.axis)) == 0.0;
}

hd::HandModel bullet_reference(const hd::HandModel& model) {
  std::array<hd::Body, hd::kDof> bodies;
  for (int i = 0; i < hd::kDof; ++i) {
    bodies[i] = model.body(i);
    if (bodies[i].armature != 0.0 && !armature_as_link_inertia(model, i)) bodies[i].armature = 0.0;
  }
  return hd::HandModel(model.side(), bodies);
}

// The solver's rows, iterations and (when asked) complementarity residual of the last step,
// read before its arrays are emptied. The residual is ours (projected_gauss_seidel.h) on
// Bullet's rows: A_ii |lambda_i - clamp(lambda_i - w_i / A_ii)|, with A_ii + CFM_ii for a soft
// row, found by one more sweep that changes nothing; it is inside the timed step.
class CountingSolver final : public btMultiBodyConstraintSolver {
 public:
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int count,
                                         const btContactSolverInfo& info) override {
    rows += m_multiBodyNonContactConstraints.size() + m_multiBodyNormalContactConstraints.size() +
            m_multiBodyFrictionContactConstraints.size() +
            m_multiBodyTorsionalFrictionContactConstraints.size() +
            m_multiBodySpinningFrictionContactConstraints.size() +
            m_tmpSolverContactConstraintPool.size() + m_tmpSolverNonContactConstraintPool.size() +
            m_tmpSolverContactFrictionConstraintPool.size();
    iterations = std::max(iterations, m_analyticsData.m_numIterationsUsed);
    if (measure_residual) residual = std::max(residual, natural_residual());
    return btMultiBodyConstraintSolver::solveGroupCacheFriendlyFinish(bodies, count, info);
  }
  void clear() {
    rows = iterations = 0;
    residual = 0.0;
  }
  int rows = 0;
  int iterations = 0;
  double residual = 0.0;
  bool measure_residual = false;

 private:
  // J_side Δv of the solve so far, as resolveSingleConstraintRowGeneric forms it.
  double side_velocity(const btMultiBody* body, int jacobian, int delta, int solver_body,
                       const btVector3& normal, const btVector3& arm) {
    double v = 0.0;
    if (body) {
      for (int i = 0; i < body->getNumDofs() + 6; ++i) {
        v += m_data.m_jacobians[jacobian + i] * m_data.m_deltaVelocities[delta + i];
      }
    } else if (solver_body >= 0) {
      btSolverBody& b = m_tmpSolverBodyPool[solver_body];
      v += normal.dot(b.internalGetDeltaLinearVelocity()) +
           arm.dot(b.internalGetDeltaAngularVelocity());
    }
    return v;
  }
  double row_residual(const btMultiBodySolverConstraint& c, double lower, double upper) {
    if (!(c.m_jacDiagABInv > 0.0)) return 0.0;  // a row Bullet disabled
    const double applied = c.m_appliedImpulse;
    const double w = side_velocity(c.m_multiBodyA, c.m_jacAindex, c.m_deltaVelAindex,
                                   c.m_solverBodyIdA, c.m_contactNormal1, c.m_relpos1CrossNormal) +
                     side_velocity(c.m_multiBodyB, c.m_jacBindex, c.m_deltaVelBindex,
                                   c.m_solverBodyIdB, c.m_contactNormal2, c.m_relpos2CrossNormal);
    const double delta = c.m_rhs - applied * c.m_cfm - w * c.m_jacDiagABInv;
    return std::abs(std::clamp(applied + delta, lower, upper) - applied) / c.m_jacDiagABInv;
  }
  double natural_residual() {
    // Rigid-body rows and rolling friction: none in these scenes, not measured.
    if (m_tmpSolverContactConstraintPool.size() + m_tmpSolverNonContactConstraintPool.size() +
            m_multiBodyTorsionalFrictionContactConstraints.size() +
            m_multiBodySpinningFrictionContactConstraints.size() >
        0) {
      return kUnknown;
    }
    double worst = 0.0;
    for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i) {
      const btMultiBodySolverConstraint& c = m_multiBodyNonContactConstraints[i];
      worst = std::max(worst, row_residual(c, c.m_lowerLimit, c.m_upperLimit));
    }
    for (int i = 0; i < m_multiBodyNormalContactConstraints.size(); ++i) {
      const btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[i];
      worst = std::max(worst, row_residual(c, c.m_lowerLimit, c.m_upperLimit));
    }
    for (int i = 0; i < m_multiBodyFrictionContactConstraints.size(); ++i) {
      const btMultiBodySolverConstraint& c = m_multiBodyFrictionContactConstraints[i];
      const double bound =
          c.m_friction *
          std::max(0.0,
                   double(m_multiBodyNormalContactConstraints[c.m_frictionIndex].m_appliedImpulse));
      worst = std::max(worst, row_residual(c, -bound, bound));
    }
    return worst;
  }
};

// Spring-dampers on joints of a multibody toward targets, treated implicitly: per joint one
// bilateral row qd' = v* - CFM lambda with CFM = 1 / (dt c + dt^2 k) and v* = (dt k (q* - q) +
// dt c qd*) / (dt c + dt^2 k), which is lambda = dt (-k (q + dt qd' - q*) - c (qd' - qd*)), the
// impulse of the spring and damper at the end of the step (scene.cpp's step 1 and 2).
class ImplicitJointSprings final : public btMultiBodyConstraint {
 public:
  struct Joint {
    int link;
    double stiffness, damping;  // N/m, N s/m or N m/rad, N m s/rad
    double target = 0.0, target_rate = 0.0;
  };
  ImplicitJointSprings(btMultiBody* body, std::vector<Joint> joints)
      : btMultiBodyConstraint(body, nullptr, -1, -1, static_cast<int>(joints.size()),
                              /*isUnilateral=*/false, MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
        joints_(std::move(joints)) {}

  Joint& joint(int row) { return joints_[static_cast<std::size_t>(row)]; }

  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    for (int r = 0; r < getNumRows(); ++r) {
      jacobianA(r)[6 + m_bodyA->getLink(joint(r).link).m_dofOffset] = 1.0;
    }
    m_numDofsFinalized = m_jacSizeBoth;
  }
  int getIslandIdA() const override {
    for (int i = 0; i < m_bodyA->getNumLinks(); ++i) {
      if (m_bodyA->getLink(i).m_collider) return m_bodyA->getLink(i).m_collider->getIslandTag();
    }
    return -1;
  }
  int getIslandIdB() const override { return -1; }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    const double dt = info.m_timeStep;
    const btVector3 zero(0, 0, 0);
    for (int r = 0; r < getNumRows(); ++r) {
      const Joint& j = joint(r);
      const double c = dt * j.damping + dt * dt * j.stiffness;
      if (!(c > 0.0)) continue;
      btMultiBodySolverConstraint& row = rows.expandNonInitializing();
      row.m_orgConstraint = this;
      row.m_orgDofIndex = r;
      // No second body: the fixed solver body, which moves nothing.
      row.m_solverBodyIdA = row.m_solverBodyIdB = data.m_fixedBodyId;
      const double rate =
          fillMultiBodyConstraint(row, data, jacobianA(r), nullptr, zero, zero, zero, zero, 0.0,
                                  info, -SIMD_INFINITY, SIMD_INFINITY);
      // No forces on the links for joint feedback, which these rows do not need.
      row.m_contactNormal1 = row.m_contactNormal2 = zero;
      row.m_relpos1CrossNormal = row.m_relpos2CrossNormal = zero;
      const double q = m_bodyA->getJointPos(j.link);
      const double target_rate =
          (dt * j.stiffness * (j.target - q) + dt * j.damping * j.target_rate) / c;
      // fill gave m_jacDiagABInv = 1 / A_ii (relaxation 1); the soft row's is 1 / (A_ii + CFM).
      const double inverse = 1.0 / (1.0 / row.m_jacDiagABInv + 1.0 / c);
      row.m_jacDiagABInv = inverse;
      row.m_rhs = (target_rate - rate) * inverse;
      row.m_cfm = inverse / c;
      row.m_rhsPenetration = 0.0;
    }
  }
  void debugDraw(btIDebugDraw* /*drawer*/) override {}

 private:
  std::vector<Joint> joints_;
};

// Collision filter groups of the contact cases: hand against panel only.
constexpr int kHandGroup = 64, kPanelGroup = 128;

// A shape placed in a link's (or the housing's) frame.
struct PlacedShape {
  btCollisionShape* shape;
  btTransform local;
};

class BulletHand final : public HandEngine {
 public:
  BulletHand(const hd::HandParameters& p, const hd::HandModel& model, const EngineOptions& options)
      : reference_(bullet_reference(model)),
        options_(options),
        dispatcher_(&configuration_),
        world_(&dispatcher_, &broadphase_, &solver_, &configuration_),
        dt_(options.dt) {
    // A global of Bullet's, restored by the destructor. Set before any collider is added: it
    // sizes the broadphase's boxes and which points the manifolds keep.
    if (options.scene) gContactBreakingThreshold = options.scene->settings.margin;
    world_.setGravity(btVector3(0, 0, 0));
    body_ = std::make_unique<btMultiBody>(hd::kDof, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                                          /*canSleep=*/false);
    body_->setBaseWorldTransform(btTransform::getIdentity());
    for (int i = 0; i < hd::kDof; ++i) {
      const hd::Body& b = reference_.body(i);
      const hd::Mat3& I = b.inertia_about_com;
      if (!I.isDiagonal(0.0)) {
        throw std::invalid_argument(std::string("Bullet: ") + b.name +
                                    ": inertia not diagonal in the body frame");
      }
      hd::Vec3 inertia = I.diagonal();
      if (b.armature != 0.0) inertia += b.armature * b.axis.cwiseAbs2();
      const hd::Vec3 parent_com =
          b.parent == hd::kTorso ? hd::Vec3::Zero() : reference_.body(b.parent).com;
      const btQuaternion rotation = bt_rotation(b.placement.rotation);
      const btVector3 pivot = bt(b.placement.origin - parent_com);
      if (b.joint == hd::JointType::prismatic) {
        body_->setupPrismatic(i, b.mass, bt(inertia), b.parent, rotation, bt(b.axis), pivot,
                              bt(b.com), /*disableParentCollision=*/true);
      } else {
        body_->setupRevolute(i, b.mass, bt(inertia), b.parent, rotation, bt(b.axis), pivot,
                             bt(b.com), /*disableParentCollision=*/true);
      }
    }
    finish(*body_);

    if (options.colliders) {
      const std::vector<Collider> colliders =
          options.scene ? scene_colliders(*options.scene) : hand_colliders(p, model);
      for (int b = 0; b < hd::kDof; ++b) {
        // Link frames sit at the centre of mass: shapes elsewhere go into a compound.
        std::vector<PlacedShape> placed;
        for (const Collider& c : colliders) {
          if (c.body != b) continue;
          btCollisionShape* shape =
              c.shape == Collider::Shape::box
                  ? keep(std::make_unique<btBoxShape>(bt(c.half_extents)))
                  : keep(std::make_unique<btCapsuleShapeX>(c.radius, 2.0 * c.half_length));
          btTransform local = btTransform::getIdentity();
          local.setOrigin(bt(c.centre - model.body(b).com));
          placed.push_back({shape, local});
        }
        if (placed.empty()) continue;
        const int group = options.scene ? kHandGroup : int(btBroadphaseProxy::DefaultFilter);
        const int mask = options.scene ? kPanelGroup : int(btBroadphaseProxy::AllFilter);
        // Bullet multiplies a pair's frictions: the hand's 1 leaves the panel's.
        link_collider(*body_, b, placed, options.scene ? 1.0 : 0.5, group, mask);
      }
    }
    if (options.joint_limits) {
      for (int i = 0; i < hd::kDof; ++i) {
        if (!reference_.has_lower_limit(i) && !reference_.has_upper_limit(i)) continue;
        const hd::Body& b = reference_.body(i);
        limits_.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
            body_.get(), i, b.lower_limit, b.upper_limit));
      }
    }
    if (options.scene) scene(*options.scene);
    for (auto& limit : limits_) world_.addMultiBodyConstraint(limit.get());
    for (auto& springs : springs_) world_.addMultiBodyConstraint(springs.get());
    // Pose the colliders (the world does it after each step).
    set_state(hd::JointVector::Zero(), hd::JointVector::Zero());
  }

  ~BulletHand() override {
    // The world's destructor touches its collision objects: take everything out first.
    for (auto& limit : limits_) world_.removeMultiBodyConstraint(limit.get());
    for (auto& springs : springs_) world_.removeMultiBodyConstraint(springs.get());
    while (world_.getNumCollisionObjects() > 0) {
      world_.removeCollisionObject(world_.getCollisionObjectArray()[0]);
    }
    for (auto& panel : panel_bodies_) world_.removeMultiBody(panel.get());
    world_.removeMultiBody(body_.get());
    gContactBreakingThreshold = saved_breaking_threshold_;
  }
  BulletHand(const BulletHand&) = delete;
  BulletHand& operator=(const BulletHand&) = delete;

  std::string name() const override { return "Bullet"; }
  const hd::HandModel& reference() const override { return reference_; }

  void set_state(const hd::JointVector& q, const hd::JointVector& qd) override {
    for (int i = 0; i < hd::kDof; ++i) {
      body_->setJointPos(i, q[i]);
      body_->setJointVel(i, qd[i]);
    }
    // Collider poses (the world updates them itself after each step).
    body_->updateCollisionObjectWorldTransforms(world_to_local_, local_origin_);
    if (options_.scene) set_panel(hd::panel_rest(options_.scene->panel));
  }
  void get_state(hd::JointVector& q, hd::JointVector& qd) const override {
    for (int i = 0; i < hd::kDof; ++i) {
      q[i] = body_->getJointPos(i);
      qd[i] = body_->getJointVel(i);
    }
  }
  void step(const hd::JointVector& tau) override {
    for (int i = 0; i < hd::kDof; ++i) body_->addJointTorque(i, tau[i]);
    solver_.clear();
    // maxSubSteps = 0: exactly one step of dt, no interpolation.
    world_.stepSimulation(dt_, 0, dt_);
  }
  void step_toward(const hd::JointVector& q_desired, const hd::JointVector& qd_desired) override {
    if (!options_.scene) HandEngine::step_toward(q_desired, qd_desired);
    for (int i = 0; i < hd::kDof; ++i) {
      springs_.front()->joint(i).target = q_desired[i];
      springs_.front()->joint(i).target_rate = qd_desired[i];
    }
    solver_.clear();
    world_.stepSimulation(dt_, 0, dt_);
  }
  StepStats last_step() const override {
    StepStats stats;
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
      stats.contacts += m->getNumContacts();
      for (int k = 0; k < m->getNumContacts(); ++k) {
        const btManifoldPoint& point = m->getContactPoint(k);
        stats.penetration = std::max(stats.penetration, -double(point.getDistance()));
        stats.normal_force += point.getAppliedImpulse() / dt_;
      }
    }
    stats.rows = solver_.rows;
    stats.solver_iterations = solver_.iterations;
    stats.residual = options_.scene ? solver_.residual : kUnknown;
    return stats;
  }
  hd::PanelVector panel_q() const override {
    if (!options_.scene) return HandEngine::panel_q();
    hd::PanelVector q = hd::panel_rest(options_.scene->panel);
    for (int i = 0; i < hd::kPanelCoordinates; ++i) {
      if (panel_joint_[i].body) q[i] = panel_joint_[i].body->getJointPos(panel_joint_[i].link);
    }
    return q;
  }
  bool panel_shape_frame(const hd::PanelVector& q, hd::PanelShape s, Frame& frame) override {
    const PanelShapeRef& ref = panel_shape_[s];
    if (!ref.object) return false;
    set_panel(q);
    const btTransform world = ref.object->getWorldTransform() * ref.local;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) frame.rotation(r, c) = world.getBasis()[r][c];
    }
    frame.origin = ours(world.getOrigin());
    return true;
  }

  void kinematics(const hd::JointVector& q) override {
    for (int i = 0; i < hd::kDof; ++i) body_->setJointPos(i, q[i]);
  }
  bool body_frame(int body, Frame& frame) const override {
    const btMatrix3x3 r = body_->localFrameToWorld(body, btMatrix3x3::getIdentity());
    for (int row = 0; row < 3; ++row) {
      for (int c = 0; c < 3; ++c) frame.rotation(row, c) = r[row][c];
    }
    // The link frame is at the centre of mass; the joint frame is com back from it.
    frame.origin = ours(body_->localPosToWorld(body, -bt(reference_.body(body).com)));
    return true;
  }
  void joint_axis(int joint, hd::Vec3& anchor, hd::Vec3& axis) const override {
    Frame f;
    body_frame(joint, f);
    axis = f.rotation * reference_.body(joint).axis;
    anchor = f.origin;
    if (reference_.body(joint).joint == hd::JointType::prismatic) {
      anchor -= body_->getJointPos(joint) * axis;
    }
  }
  hd::Vec3 centre_of_mass(int body) const override {
    return ours(body_->localPosToWorld(body, btVector3(0, 0, 0)));
  }
  hd::JointVector accelerations(const hd::JointVector& q, const hd::JointVector& qd,
                                const hd::JointVector& tau) override {
    set_state(q, qd);
    body_->clearForcesAndTorques();
    for (int i = 0; i < hd::kDof; ++i) body_->addJointTorque(i, tau[i]);
    // ABA with dt = 1 s adds q̈ to the velocities (what stepSimulation does with dt): read it
    // back as the change, through the public API rather than the scratch layout.
    body_->computeAccelerationsArticulatedBodyAlgorithmMultiDof(1.0, scratch_r_, scratch_v_,
                                                                scratch_m_, false, false, false);
    body_->clearForcesAndTorques();
    hd::JointVector qdd;
    for (int i = 0; i < hd::kDof; ++i) qdd[i] = body_->getJointVel(i) - qd[i];
    return qdd;
  }

  // After a step Bullet must have cleared the torques it was given (else they add up).
  bool torques_cleared() const {
    for (int i = 0; i < hd::kDof; ++i) {
      if (body_->getJointTorque(i) != 0.0) return false;
    }
    return true;
  }

 private:
  btCollisionShape* keep(std::unique_ptr<btCollisionShape> shape) {
    // Bullet rounds a box's edges by its margin (0.04 m by default, more than the RTRN cap's
    // half height): 0.1 mm keeps the boxes' shapes.
    if (shape->getShapeType() == BOX_SHAPE_PROXYTYPE) shape->setMargin(1e-4);
    shapes_.push_back(std::move(shape));
    return shapes_.back().get();
  }
  // One shape at the frame, as itself; otherwise a compound of the shapes placed in it.
  btCollisionShape* combine(const std::vector<PlacedShape>& placed) {
    if (placed.size() == 1 && placed[0].local == btTransform::getIdentity()) return placed[0].shape;
    auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false);
    for (const PlacedShape& s : placed) compound->addChildShape(s.local, s.shape);
    return keep(std::move(compound));
  }
  btMultiBodyLinkCollider* link_collider(btMultiBody& body, int link,
                                         const std::vector<PlacedShape>& placed, double friction,
                                         int group, int mask) {
    auto collider = std::make_unique<btMultiBodyLinkCollider>(&body, link);
    collider->setCollisionShape(combine(placed));
    collider->setFriction(friction);
    body.getLink(link).m_collider = collider.get();
    world_.addCollisionObject(collider.get(), group, mask);
    colliders_.push_back(std::move(collider));
    return colliders_.back().get();
  }
  void finish(btMultiBody& body) {
    body.finalizeMultiDof();
    body.setLinearDamping(0.0);
    body.setAngularDamping(0.0);
    body.setMaxCoordinateVelocity(std::numeric_limits<btScalar>::infinity());
    body.setHasSelfCollision(false);
    body.setUseGyroTerm(true);
    world_.addMultiBody(&body);
  }
  void set_panel(const hd::PanelVector& q) {
    for (int i = 0; i < hd::kPanelCoordinates; ++i) {
      if (!panel_joint_[i].body) continue;
      panel_joint_[i].body->setJointPos(panel_joint_[i].link, q[i]);
      panel_joint_[i].body->setJointVel(panel_joint_[i].link, 0.0);
    }
    for (auto& panel : panel_bodies_) {
      panel->updateCollisionObjectWorldTransforms(world_to_local_, local_origin_);
    }
  }

  // The solver as ours, the hand's PD, the panel.
  void scene(const hd::SceneModel& scene) {
    const hd::SceneSettings& s = scene.settings;
    btContactSolverInfo& info = world_.getSolverInfo();
    info.m_numIterations = s.solver.max_sweeps;
    // Stop when no impulse changed by more than 1e-12 N s in a sweep (Bullet measures nothing
    // else; ours stops on the residual, in m/s).
    info.m_leastSquaresResidualThreshold = 1e-24;
    info.m_erp2 = s.erp;              // contacts
    info.m_erp = s.limit_correction;  // limits and stops, without split impulse
    info.m_splitImpulse = false;
    info.m_solverMode = SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_DISABLE_IMPLICIT_CONE_FRICTION |
                        SOLVER_USE_ARTICULATED_WARMSTARTING;
    info.m_articulatedWarmstartingFactor = 1.0;  // ours starts from the last impulses as they are
    solver_.measure_residual = true;

    std::vector<ImplicitJointSprings::Joint> pd;
    for (int i = 0; i < hd::kDof; ++i) {
      pd.push_back({i, scene.gains[1].stiffness[i], scene.gains[1].damping[i]});
    }
    springs_.push_back(std::make_unique<ImplicitJointSprings>(body_.get(), std::move(pd)));

    const hd::PanelParameters& p = scene.panel;
    const hd::PanelPose rest = hd::panel_pose(p, hd::panel_rest(p));
    const double friction = s.friction / std::sqrt(2.0);  // ours' box: |lambda_t| <= mu/sqrt 2
    // The housing.
    housing_ = std::make_unique<btCollisionObject>();
    housing_->setCollisionShape(
        keep(std::make_unique<btBoxShape>(bt(rest.box[hd::kHousing].half))));
    housing_->setWorldTransform(
        btTransform(bt_matrix(rest.box[hd::kHousing].rotation), bt(rest.box[hd::kHousing].center)));
    housing_->setFriction(friction);
    world_.addCollisionObject(housing_.get(), kPanelGroup, kHandGroup);
    panel_shape_[hd::kHousing] = {housing_.get(), btTransform::getIdentity()};

    const auto has = [&](hd::PanelCoordinate i) {
      return std::find(options_.elements.begin(), options_.elements.end(), i) !=
             options_.elements.end();
    };
    if (has(hd::kRtrn)) {
      const Frame frame{hd::Mat3::Identity(), rest.box[hd::kRtrnCap].center};
      const auto j = hd::panel_point_jacobian(p, rest, hd::kRtrnCap, frame.origin);
      panel_chain(p, rest, frame, {{hd::kRtrn, true, j.col(hd::kRtrn)}}, {hd::kRtrnCap}, friction);
    }
    if (has(hd::kJoyX)) {
      if (!has(hd::kJoyY) || !has(hd::kJoyZ) || !has(hd::kJoyRot)) {
        throw std::invalid_argument("Bullet: the joystick needs all four of its coordinates");
      }
      const Frame frame{rest.grip_rotation, rest.grip_origin};
      const hd::Mat3 to_frame = frame.rotation.transpose();
      const auto j = hd::panel_point_jacobian(p, rest, hd::kGrip, frame.origin);
      std::vector<ChainJoint> joints{{hd::kJoyX, true, to_frame * j.col(hd::kJoyX)}};
      // Each turn's axis in the frame the turns before it leave (world/panel.h's chain).
      for (int k = 0; k < 3; ++k) {
        joints.push_back(
            {static_cast<hd::PanelCoordinate>(hd::kJoyY + k), false, to_frame * rest.turn_axes[k]});
      }
      // The AAH cap rides on the grip, its own button left out (no finger reaches it).
      panel_chain(p, rest, frame, joints, {hd::kGrip, hd::kAahCap}, friction);
    }
  }

  struct ChainJoint {
    hd::PanelCoordinate coordinate;
    bool prismatic;
    hd::Vec3 axis;  // in the element's frame at rest
  };
  // An element as a fixed-base chain of links at the element's frame origin, one per
  // coordinate, carrying the shapes on its last link. Our elements have a diagonal inertia,
  // each coordinate its own: a prismatic link gets it as mass, a revolute one as inertia about
  // its axis only (exact while the parent's angular velocity stays perpendicular to the axis:
  // the first turn, the second; the twist after two turns couples with joy.y by sin(joy.z)).
  void panel_chain(const hd::PanelParameters& p, const hd::PanelPose& rest, const Frame& frame,
                   const std::vector<ChainJoint>& joints, const std::vector<hd::PanelShape>& shapes,
                   double friction) {
    const int n = static_cast<int>(joints.size());
    auto body = std::make_unique<btMultiBody>(n, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                                              /*canSleep=*/false);
    body->setBaseWorldTransform(btTransform(bt_matrix(frame.rotation), bt(frame.origin)));
    const btVector3 zero(0, 0, 0);
    std::vector<ImplicitJointSprings::Joint> springs;
    for (int k = 0; k < n; ++k) {
      const ChainJoint& j = joints[static_cast<std::size_t>(k)];
      const hd::ElementParameters& e = p.elements[j.coordinate];
      if (e.detent) throw std::invalid_argument(std::string("Bullet: no detent for ") + e.name);
      if (j.prismatic) {
        body->setupPrismatic(k, e.inertia, zero, k - 1, btQuaternion::getIdentity(), bt(j.axis),
                             zero, zero, true);
      } else {
        body->setupRevolute(k, 0.0, bt(e.inertia * j.axis.cwiseAbs2()), k - 1,
                            btQuaternion::getIdentity(), bt(j.axis), zero, zero, true);
      }
      // The preload as the spring's rest point: -(preload + k q) = -k (q + preload / k).
      springs.push_back({k, e.stiffness, e.damping, -e.preload / e.stiffness});
      panel_joint_[j.coordinate] = {body.get(), k};
    }
    finish(*body);
    const hd::Mat3 to_frame = frame.rotation.transpose();
    std::vector<PlacedShape> placed;
    for (hd::PanelShape s : shapes) {
      btTransform local;
      if (rest.is_box[s]) {
        const hd::Box& b = rest.box[s];
        placed.push_back({keep(std::make_unique<btBoxShape>(bt(b.half))),
                          btTransform(bt_matrix(to_frame * b.rotation),
                                      bt(to_frame * (b.center - frame.origin)))});
      } else {
        const hd::Capsule& c = rest.capsule[s];
        const hd::Vec3 along = to_frame * (c.b - c.a);
        const hd::Mat3 turn =
            Eigen::Quaterniond::FromTwoVectors(hd::Vec3::UnitX(), along).toRotationMatrix();
        placed.push_back(
            {keep(std::make_unique<btCapsuleShapeX>(c.radius, along.norm())),
             btTransform(bt_matrix(turn), bt(to_frame * (0.5 * (c.a + c.b) - frame.origin)))});
      }
    }
    btMultiBodyLinkCollider* collider =
        link_collider(*body, n - 1, placed, friction, kPanelGroup, kHandGroup);
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      panel_shape_[shapes[k]] = {collider, placed[k].local};
    }
    for (int k = 0; k < n; ++k) {
      const hd::ElementParameters& e = p.elements[joints[static_cast<std::size_t>(k)].coordinate];
      limits_.push_back(
          std::make_unique<btMultiBodyJointLimitConstraint>(body.get(), k, e.lower, e.upper));
    }
    springs_.push_back(std::make_unique<ImplicitJointSprings>(body.get(), std::move(springs)));
    panel_bodies_.push_back(std::move(body));
  }

  struct PanelJoint {
    btMultiBody* body = nullptr;
    int link = 0;
  };
  struct PanelShapeRef {
    const btCollisionObject* object = nullptr;
    btTransform local = btTransform::getIdentity();
  };

  hd::HandModel reference_;
  EngineOptions options_;
  double saved_breaking_threshold_ = gContactBreakingThreshold;
  // Declared in construction order; the world last, so it goes first.
  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  CountingSolver solver_;
  std::unique_ptr<btMultiBody> body_;
  std::vector<std::unique_ptr<btMultiBody>> panel_bodies_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::unique_ptr<btCollisionObject> housing_;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits_;
  std::vector<std::unique_ptr<ImplicitJointSprings>> springs_;  // the hand's first
  std::array<PanelJoint, hd::kPanelCoordinates> panel_joint_{};
  std::array<PanelShapeRef, hd::kPanelShapes> panel_shape_{};
  btMultiBodyDynamicsWorld world_;
  double dt_;
  btAlignedObjectArray<btScalar> scratch_r_;
  btAlignedObjectArray<btVector3> scratch_v_;
  btAlignedObjectArray<btMatrix3x3> scratch_m_;
  btAlignedObjectArray<btQuaternion> world_to_local_;
  btAlignedObjectArray<btVector3> local_origin_;
};

}  // namespace

std::unique_ptr<HandEngine> make_bullet_hand(const hd::HandParameters& p,
                                             const hd::HandModel& model,
                                             const EngineOptions& options) {
  auto hand = std::make_unique<BulletHand>(p, model, options);
  // One step with a torque, then check Bullet cleared it.
  hand->step(hd::JointVector::Constant(1e-6));
  if (!hand->torques_cleared()) throw std::runtime_error("Bullet: joint torques not cleared");
  hand->set_state(hd::JointVector::Zero(), hd::JointVector::Zero());
  return hand;
}

std::string bullet_version() {
  return "Bullet " + std::to_string(btGetVersion() / 100) + "." +
         std::to_string(btGetVersion() % 100) + (btIsDoublePrecision() ? " (double)" : " (float!)");
}

std::vector<std::string> bullet_model_notes(const hd::HandModel& model) {
  std::vector<std::string> notes;
  for (int i = 0; i < hd::kDof; ++i) {
    const hd::Body& b = model.body(i);
    if (b.armature == 0.0) continue;
    notes.push_back(std::string(b.name) + " armature " + std::to_string(b.armature) +
                    (armature_as_link_inertia(model, i)
                         ? ": exact, as inertia on its massless link"
                         : ": dropped (no armature in Bullet; reference model without it)"));
  }
  return notes;
}

}  // namespace lifeline::hand_engines
