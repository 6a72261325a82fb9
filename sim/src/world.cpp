#include "rearrange/sim/world.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <BulletCollision/CollisionShapes/btShapeHull.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include "rearrange/robots/mesh.h"

#ifndef BT_USE_DOUBLE_PRECISION
#error "Bullet must be used in double precision (pkg-config bullet-float64)"
#endif

namespace rearrange::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// collision groups: everything collides with everything except the robot with itself (its
// links overlap at the joints by design) and the statics with each other
constexpr int kGroupTable = 64, kGroupDisk = 128, kGroupRobot = 256;
constexpr int kMaskTable = kGroupDisk | kGroupRobot, kMaskDisk = kGroupTable | kGroupDisk | kGroupRobot,
              kMaskRobot = kGroupDisk | kGroupTable;

btVector3 bt(const Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Vector3d eig(const btVector3& v) { return Vector3d(v.x(), v.y(), v.z()); }

btTransform bt(const Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(basis, bt(Vector3d(t.translation())));
}

Isometry3d eig(const btTransform& t) {
  Isometry3d out = Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = b[i][j];
  out.translation() = eig(t.getOrigin());
  return out;
}

btQuaternion btQuat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

// Bullet pads every broadphase box by the library-wide contact breaking threshold (2 cm): at
// our scale (disks 1.6 cm high, a few mm apart) that pairs the arm at its safe height with the
// disks below it and each disk with its neighbours, so every body joins one island with the
// never-resting arm and no disk ever sleeps. This world pads by its own, small amount instead,
// otherwise as btCollisionWorld::updateSingleAabb (the box of the predicted pose included).
class EpisodeDynamicsWorld : public btMultiBodyDynamicsWorld {
 public:
  EpisodeDynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                       btMultiBodyConstraintSolver* solver, btCollisionConfiguration* config,
                       double padding, bool skip_sleeping)
      : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, config),
        padding_(padding),
        skip_sleeping_(skip_sleeping) {}

  // Bullet predicts the motion of every dynamic body each step, asleep or not (damping and an
  // integration of zero velocities: pow, cos and a quaternion round trip per body). A sleeping
  // body's velocities are zero and its prediction is recomputed from its pose once it wakes, so
  // the kinematic robot's worlds skip it; the multibody worlds keep Bullet's loop.
  void predictUnconstraintMotion(btScalar step) override {
    if (!skip_sleeping_) {
      btMultiBodyDynamicsWorld::predictUnconstraintMotion(step);
      return;
    }
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      btRigidBody* body = m_nonStaticRigidBodies[i];
      if (body->isStaticOrKinematicObject() || !body->isActive()) continue;
      body->applyDamping(step);
      body->predictIntegratedTransform(step, body->getInterpolationWorldTransform());
    }
    predictMultiBodyTransforms(step);
  }

  void updateAabbs() override {
    const btVector3 pad(padding_, padding_, padding_);
    for (int i = 0; i < m_collisionObjects.size(); ++i) {
      btCollisionObject* o = m_collisionObjects[i];
      if (!m_forceUpdateAllAabbs && !o->isActive()) continue;
      btVector3 lo, hi;
      o->getCollisionShape()->getAabb(o->getWorldTransform(), lo, hi);
      if (getDispatchInfo().m_useContinuous && o->getInternalType() == btCollisionObject::CO_RIGID_BODY &&
          !o->isStaticOrKinematicObject()) {
        btVector3 lo2, hi2;
        o->getCollisionShape()->getAabb(o->getInterpolationWorldTransform(), lo2, hi2);
        lo.setMin(lo2);
        hi.setMax(hi2);
      }
      m_broadphasePairCache->setAabb(o->getBroadphaseHandle(), lo - pad, hi + pad, m_dispatcher1);
    }
  }

 private:
  double padding_;
  bool skip_sleeping_;
};

}  // namespace

const char* robotDynamicsName(RobotDynamics d) {
  return d == RobotDynamics::kKinematic ? "kinematic" : "multibody";
}

RobotDynamics robotDynamicsFromName(const std::string& name, const std::string& field) {
  if (name == "multibody") return RobotDynamics::kMultibody;
  if (name == "kinematic") return RobotDynamics::kKinematic;
  throw std::invalid_argument(field + ": must be multibody or kinematic, got '" + name + "'");
}

struct World::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics;  // table, walls
  std::vector<std::unique_ptr<btRigidBody>> disks;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btMultiBodyFixedConstraint>> grasps;  // as World::held_
  std::vector<Vector3d> link_com;  // Bullet link frames sit at the centre of mass, link axes
  // kinematic robot: one body per model link (index = model link), each with a motion state
  // that step() sets, and the grasps as fixed constraints (as World::held_)
  std::vector<std::unique_ptr<btDefaultMotionState>> link_states;
  std::vector<std::unique_ptr<btRigidBody>> links;
  std::vector<std::unique_ptr<btFixedConstraint>> fixed_grasps;
  Eigen::VectorXd q, qd, q_target, qd_target;  // kinematic: applied and commanded joint state
  std::vector<Isometry3d> poses;               // kinematic: the model's link frames at q

  explicit Impl(const WorldDef& def) {
    // the dynamic tree fattens a moved box by the library-wide gDbvtMargin (5 cm by default),
    // which links islands just as the padding does (see EpisodeDynamicsWorld); every World
    // sets the same value, so episodes stay reproducible
    gDbvtMargin = def.broadphase_margin;
    // a body at rest this long sleeps (Bullet's global, 2 s by default; set by every World like
    // gDbvtMargin): the kinematic robot never shakes a disk it left, so its disks may sleep
    // after 0.5 s; the multibody keeps the 2 s its reports were measured with
    gDeactivationTime = def.robot_dynamics == RobotDynamics::kKinematic ? 0.5 : 2.0;
    world = std::make_unique<EpisodeDynamicsWorld>(&dispatcher, &broadphase, &solver, &config,
                                                   def.broadphase_padding,
                                                   def.robot_dynamics == RobotDynamics::kKinematic);
    // boxes of sleeping bodies stay as they are
    world->setForceUpdateAllAabbs(false);
    world->getDispatchInfo().m_deterministicOverlappingPairs = true;
  }

  btCollisionShape* own(btCollisionShape* s) {
    shapes.emplace_back(s);
    return s;
  }

  // A compound of the link's collision geometries, in the Bullet link frame (centre of mass).
  btCollisionShape* linkShape(const robots::Link& link, const Vector3d& com, double margin) {
    if (link.collisions.empty()) return nullptr;
    auto* compound = static_cast<btCompoundShape*>(own(new btCompoundShape()));
    Isometry3d to_com = Isometry3d::Identity();
    to_com.translation() = -com;
    for (const robots::Geometry& g : link.collisions) {
      btCollisionShape* child = nullptr;
      switch (g.kind) {
        case robots::GeometryKind::kBox:
          child = own(new btBoxShape(bt(Vector3d(g.box_size / 2))));
          break;
        case robots::GeometryKind::kCylinder:
          child = own(new btCylinderShapeZ(btVector3(g.radius, g.radius, g.length / 2)));
          break;
        case robots::GeometryKind::kSphere:
          child = own(new btSphereShape(g.radius));
          break;
        case robots::GeometryKind::kMesh: {
          // convex hull of the mesh, reduced by btShapeHull: contact detection only needs the
          // envelope of each link
          const robots::TriangleMesh& mesh = robots::cachedMesh(g.mesh_path, g.mesh_scale);
          btConvexHullShape full;
          for (const Vector3d& v : mesh.vertices) full.addPoint(bt(v), false);
          full.recalcLocalAabb();
          full.setMargin(0);
          btShapeHull hull(&full);
          hull.buildHull(0);
          auto* reduced = new btConvexHullShape();
          for (int i = 0; i < hull.numVertices(); ++i) reduced->addPoint(hull.getVertexPointer()[i], false);
          reduced->recalcLocalAabb();
          reduced->setMargin(margin);
          child = own(reduced);
          break;
        }
      }
      compound->addChildShape(bt(to_com * g.origin), child);
    }
    return compound;
  }
};

World::World(const WorldDef& def, const std::vector<DiskDef>& disk_defs, const robots::RobotModel& robot,
             const Isometry3d& robot_base, const Eigen::VectorXd& q0)
    : def_(def), robot_(robot), base_(robot_base), impl_(std::make_unique<Impl>(def)) {
  if (q0.size() != robot.dof()) throw std::invalid_argument("World: q0 has the wrong size");
  Impl& w = *impl_;
  w.world->setGravity(btVector3(0, 0, -def.gravity));

  // table: a static box whose top is z = 0; then the walls (of a tray), static boxes like it
  std::vector<StaticBox> statics{{Vector3d(def.table_width / 2, def.table_depth / 2, -def.table_thickness / 2),
                                  Vector3d(def.table_width, def.table_depth, def.table_thickness)}};
  statics.insert(statics.end(), def.walls.begin(), def.walls.end());
  for (const StaticBox& box : statics) {
    auto* shape = w.own(new btBoxShape(bt(Vector3d(box.size / 2))));
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape);
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(bt(box.centre));
    info.m_friction = def.table_friction;
    info.m_restitution = 0;
    w.statics.push_back(std::make_unique<btRigidBody>(info));
    w.statics.back()->setUserIndex(Contact::kTable);
    w.statics.back()->setUserIndex2(-1);
    w.world->addRigidBody(w.statics.back().get(), kGroupTable, kMaskTable);
  }

  // disks: the y half extent equals the radius, so Bullet sizes the margin from min(r, h/2)
  disk_count_ = disk_defs.size();
  for (std::size_t i = 0; i < disk_defs.size(); ++i) {
    const DiskDef& d = disk_defs[i];
    auto* shape = w.own(new btCylinderShapeZ(btVector3(d.radius, d.radius, def.disk_height / 2)));
    double mass = def.disk_density * M_PI * d.radius * d.radius * def.disk_height;
    if (d.mass_scale != 1) mass *= d.mass_scale;
    btVector3 inertia;
    shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(btVector3(d.xy.x(), d.xy.y(), def.disk_height / 2));
    info.m_friction = d.friction >= 0 ? d.friction : def.disk_friction;
    info.m_restitution = 0;
    // Bullet's defaults (0.8 m/s, 1 rad/s) would put slowly sliding disks to sleep; these match
    // the executor's "at rest" speed (1 mm/s), and resting disks are far below them (1e-8 m/s)
    info.m_linearSleepingThreshold = 0.001;
    info.m_angularSleepingThreshold = 0.01;
    w.disks.push_back(std::make_unique<btRigidBody>(info));
    w.disks.back()->setUserIndex(Contact::kDisk);
    w.disks.back()->setUserIndex2(static_cast<int>(i));
    w.world->addRigidBody(w.disks.back().get(), kGroupDisk, kMaskDisk);
    if (def.objects_start_asleep) w.disks.back()->setActivationState(ISLAND_SLEEPING);
  }

  w.link_com.resize(robot.links.size());
  for (std::size_t l = 0; l < robot.links.size(); ++l) w.link_com[l] = robot.links[l].inertial.com;
  w.link_com[0].setZero();  // the fixed base's frame is the root link frame
  if (def.robot_dynamics == RobotDynamics::kKinematic)
    buildKinematicRobot(q0);
  else
    buildMultibodyRobot(q0);
}

void World::buildKinematicRobot(const Eigen::VectorXd& q0) {
  Impl& w = *impl_;
  w.q = w.q_target = q0;
  w.qd = w.qd_target = Eigen::VectorXd::Zero(q0.size());
  w.poses = robot_.linkPoses(base_, q0);
  const std::vector<Isometry3d>& poses = w.poses;
  // bodies in model link order, base first (fixed insertion order), each at its centre of mass
  for (std::size_t l = 0; l < robot_.links.size(); ++l) {
    btCollisionShape* shape = w.linkShape(robot_.links[l], w.link_com[l], def_.collision_margin);
    const bool ghost = shape == nullptr;  // a link without geometry: a frame that holds disks
    if (ghost) shape = w.own(new btSphereShape(1e-3));
    Isometry3d at = poses[l];
    at.translation() += at.linear() * w.link_com[l];
    w.link_states.push_back(std::make_unique<btDefaultMotionState>(bt(at)));
    // friction and restitution: Bullet's defaults, as the multibody's link colliders have
    btRigidBody::btRigidBodyConstructionInfo info(0, w.link_states.back().get(), shape);
    auto body = std::make_unique<btRigidBody>(info);
    // the root link never moves: static, as the multibody's fixed base, so Bullet skips its
    // pair with the table (the pedestal's box overlaps it); the others follow the joints
    if (l > 0) {
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      body->setActivationState(DISABLE_DEACTIVATION);
    }
    body->setUserIndex(Contact::kRobot);
    body->setUserIndex2(static_cast<int>(l));
    w.world->addRigidBody(body.get(), kGroupRobot, ghost ? 0 : kMaskRobot);
    w.links.push_back(std::move(body));
  }
}

void World::buildMultibodyRobot(const Eigen::VectorXd& q0) {
  Impl& w = *impl_;
  const robots::RobotModel& robot = robot_;
  const WorldDef& def = def_;
  // robot: links[0] is a fixed base, every joint's child link a Bullet link at its centre of mass
  const int n = robot.dof();
  w.body = std::make_unique<btMultiBody>(n, 0.0, btVector3(0, 0, 0), true, false);
  btMultiBody& mb = *w.body;
  mb.setBaseWorldTransform(bt(base_));
  for (int i = 0; i < n; ++i) {
    const robots::Joint& j = robot.joints[static_cast<std::size_t>(i)];
    const robots::Link& link = robot.links[static_cast<std::size_t>(i) + 1];
    Vector3d inertia = link.inertial.inertia.diagonal();  // products of inertia are dropped
    double mass = link.inertial.mass;
    if (mass <= 0) {
      mass = 1e-3;
      inertia = Vector3d::Constant(1e-6);
    }
    const btQuaternion parent_to_this = btQuat(j.origin.linear().transpose());
    const Vector3d pivot_from_parent_com = j.origin.translation() - w.link_com[static_cast<std::size_t>(i)];
    const Vector3d com = w.link_com[static_cast<std::size_t>(i) + 1];
    if (j.type == robots::JointType::kRevolute)
      mb.setupRevolute(i, mass, bt(inertia), i - 1, parent_to_this, bt(j.axis), bt(pivot_from_parent_com), bt(com), true);
    else
      mb.setupPrismatic(i, mass, bt(inertia), i - 1, parent_to_this, bt(j.axis), bt(pivot_from_parent_com), bt(com), true);
  }
  mb.finalizeMultiDof();
  // joint state lives in buffers that finalizeMultiDof allocates
  for (int i = 0; i < n; ++i) {
    mb.setJointPos(i, q0[i]);
    mb.setJointVel(i, 0);
  }
  mb.setHasSelfCollision(false);
  mb.setLinearDamping(0);
  mb.setAngularDamping(0);
  mb.setMaxCoordinateVelocity(20);
  w.world->addMultiBody(&mb);

  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  mb.forwardKinematics(scratch_q, scratch_m);
  // colliders: base first, then links in order (fixed insertion order)
  for (int l = -1; l < n; ++l) {
    const robots::Link& link = robot.links[static_cast<std::size_t>(l + 1)];
    btCollisionShape* shape = w.linkShape(link, w.link_com[static_cast<std::size_t>(l + 1)], def.collision_margin);
    // Bullet solves a joint motor in the island of its link's collider and drops it when the
    // link has none, so links without geometry get a point that collides with nothing
    const bool ghost = shape == nullptr;
    if (ghost) shape = w.own(new btSphereShape(1e-3));
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, l);
    col->setCollisionShape(shape);
    col->setUserIndex(Contact::kRobot);
    col->setUserIndex2(l + 1);
    if (l < 0) {
      col->setWorldTransform(mb.getBaseWorldTransform());
      mb.setBaseCollider(col.get());
    } else {
      col->setWorldTransform(mb.getLink(l).m_cachedWorldTransform);
      mb.getLink(l).m_collider = col.get();
    }
    w.world->addCollisionObject(col.get(), kGroupRobot, ghost ? 0 : kMaskRobot);
    w.colliders.push_back(std::move(col));
  }
  mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);

  for (int i = 0; i < n; ++i) {
    const robots::Joint& j = robot.joints[static_cast<std::size_t>(i)];
    const double max_impulse = (j.max_effort > 0 ? j.max_effort : 100.0) * def.time_step;
    auto motor = std::make_unique<btMultiBodyJointMotor>(&mb, i, 0, 0.0, max_impulse);
    motor->setPositionTarget(q0[i], def.motor_kp);
    motor->setVelocityTarget(0, def.motor_kd);
    w.world->addMultiBodyConstraint(motor.get());
    w.motors.push_back(std::move(motor));
  }
}

namespace {

// Drops every overlapping pair; see ~World.
struct DropEveryPair : btOverlapCallback {
  bool processOverlap(btBroadphasePair&) override { return true; }
};

}  // namespace

World::~World() {
  Impl& w = *impl_;
  // Removing a body scans the whole pair cache for its pairs: with 10000 disks on a tray that
  // made the teardown take seconds (O(bodies x pairs)). Empty the cache once, in O(pairs).
  DropEveryPair drop;
  w.broadphase.getOverlappingPairCache()->processAllOverlappingPairs(&drop, &w.dispatcher);
  for (auto& g : w.grasps) w.world->removeMultiBodyConstraint(g.get());
  for (auto& g : w.fixed_grasps) w.world->removeConstraint(g.get());
  for (auto& m : w.motors) w.world->removeMultiBodyConstraint(m.get());
  for (auto& c : w.colliders) w.world->removeCollisionObject(c.get());
  for (auto& l : w.links) w.world->removeRigidBody(l.get());
  if (w.body) w.world->removeMultiBody(w.body.get());
  for (auto& d : w.disks) w.world->removeRigidBody(d.get());
  for (auto& s : w.statics) w.world->removeRigidBody(s.get());
}

void World::setJointTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  if (kinematic()) {
    impl_->q_target = q;
    impl_->qd_target = qd;
    return;
  }
  for (std::size_t i = 0; i < impl_->motors.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    impl_->motors[i]->setPositionTarget(q[k], def_.motor_kp);
    impl_->motors[i]->setVelocityTarget(qd[k], def_.motor_kd);
  }
}

void World::step() {
  Impl& w = *impl_;
  if (kinematic()) {
    // the links at the commanded posture; Bullet's saveKinematicState (at the start of the
    // step) moves each body there and gives it the velocity of the move, for the contacts
    w.q = w.q_target;
    w.qd = w.qd_target;
    w.poses = robot_.linkPoses(base_, w.q);
    for (std::size_t l = 1; l < w.poses.size(); ++l) {
      Isometry3d at = w.poses[l];
      at.translation() += at.linear() * w.link_com[l];
      w.link_states[l]->setWorldTransform(bt(at));
    }
    w.world->stepSimulation(def_.time_step, 0, def_.time_step);
    ++steps_;
    return;
  }
  for (const auto& [model_link, held] : held_) {
    // the held disk's weight acts on the holding link (see attach); Bullet clears link forces
    // after every step
    btRigidBody& disk = *w.disks[static_cast<std::size_t>(held)];
    const int link = model_link - 1;
    const btVector3 weight(0, 0, -def_.gravity / disk.getInvMass());
    const btVector3 arm = disk.getCenterOfMassPosition() - w.body->getLink(link).m_cachedWorldTransform.getOrigin();
    w.body->addLinkForce(link, weight);
    w.body->addLinkTorque(link, arm.cross(weight));
  }
  // maxSubSteps = 0: exactly one step of def_.time_step, no interpolation
  w.world->stepSimulation(def_.time_step, 0, def_.time_step);
  ++steps_;
}

bool World::kinematic() const { return def_.robot_dynamics == RobotDynamics::kKinematic; }

Eigen::VectorXd World::jointPositions() const {
  if (kinematic()) return impl_->q;
  Eigen::VectorXd q(robot_.dof());
  for (int i = 0; i < robot_.dof(); ++i) q[i] = impl_->body->getJointPos(i);
  return q;
}

Eigen::VectorXd World::jointVelocities() const {
  if (kinematic()) return impl_->qd;
  Eigen::VectorXd qd(robot_.dof());
  for (int i = 0; i < robot_.dof(); ++i) qd[i] = impl_->body->getJointVel(i);
  return qd;
}

std::vector<Isometry3d> World::linkPoses() const {
  return kinematic() ? impl_->poses : robot_.linkPoses(base_, jointPositions());
}

Isometry3d World::toolPose() const { return linkPoses().back() * robot_.tool; }

Isometry3d World::diskPose(std::size_t i) const { return eig(impl_->disks.at(i)->getWorldTransform()); }
Vector3d World::diskLinearVelocity(std::size_t i) const { return eig(impl_->disks.at(i)->getLinearVelocity()); }
Vector3d World::diskAngularVelocity(std::size_t i) const { return eig(impl_->disks.at(i)->getAngularVelocity()); }
bool World::diskSleeping(std::size_t i) const { return impl_->disks.at(i)->getActivationState() == ISLAND_SLEEPING; }

void World::attach(std::size_t i) {
  // the tool is on the last link
  attach(i, static_cast<int>(robot_.links.size()) - 1, toolPose().translation());
}

void World::attach(std::size_t i, int model_link, const Vector3d& pivot) {
  if (heldBy(model_link) >= 0) throw std::logic_error("attach: the link already holds a disk");
  if (model_link < 1 || model_link > robot_.dof()) throw std::invalid_argument("attach: not a moving link");
  for (const auto& h : held_)
    if (h.second == static_cast<int>(i)) throw std::logic_error("attach: the disk is already held");
  Impl& w = *impl_;
  if (kinematic()) {
    attachKinematic(i, model_link, pivot);
    return;
  }
  btMultiBody& mb = *w.body;
  const int link = model_link - 1;
  btRigidBody& disk = *w.disks.at(i);
  // the link's Bullet frame (centre of mass, link axes) from today's joint positions: the
  // collider's cached transform is a step old (0.2 mm at descent speed), while the solver
  // places the pivot with the current ones
  const auto ml = static_cast<std::size_t>(model_link);
  Isometry3d link_pose = robot_.linkPoses(base_, jointPositions())[ml];
  link_pose.translation() += link_pose.linear() * w.link_com[ml];
  const btTransform link_world = bt(link_pose);
  const btTransform disk_world = disk.getWorldTransform();
  // pivot at the tool point; frames keep today's relative orientation
  const btVector3 tcp = bt(pivot);
  const btVector3 pivot_a = link_world.inverse() * tcp;
  const btVector3 pivot_b = disk_world.inverse() * tcp;
  // Bullet turns the frames to world as R_link * frameInA for a link but frameInB^T * R_disk
  // for a rigid body, so frameInA = R_link^T R_disk, frameInB = I agree at today's relative
  // orientation (R_link^T and R_disk^T would turn a disk at yaw a to -a)
  auto grasp = std::make_unique<btMultiBodyFixedConstraint>(&mb, link, &disk, pivot_a, pivot_b,
                                                            link_world.getBasis().transpose() * disk_world.getBasis(),
                                                            btMatrix3x3::getIdentity());
  grasp->setMaxAppliedImpulse(50.0);
  w.world->addMultiBodyConstraint(grasp.get());
  w.grasps.push_back(std::move(grasp));
  disk.setActivationState(DISABLE_DEACTIVATION);
  // Bullet's multibody constraint rows do not see a rigid body's gravity impulse of the step,
  // so a held disk would hang g dt^2 / erp (0.85 mm at 240 Hz) below where it was attached:
  // at attach that pulls it about 1 mm into the table and tips it against a neighbour when
  // lifted. While held its weight acts on the tool link instead (step()).
  disk.setFlags(disk.getFlags() | BT_DISABLE_WORLD_GRAVITY);
  disk.setGravity(btVector3(0, 0, 0));
  // no contacts between the held disk and the robot
  btBroadphaseProxy* proxy = disk.getBroadphaseHandle();
  proxy->m_collisionFilterMask = kGroupTable | kGroupDisk;
  w.world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(proxy, &w.dispatcher);
  held_.emplace_back(model_link, static_cast<int>(i));
}

void World::attachKinematic(std::size_t i, int model_link, const Vector3d& pivot) {
  Impl& w = *impl_;
  btRigidBody& link = *w.links[static_cast<std::size_t>(model_link)];
  btRigidBody& disk = *w.disks.at(i);
  // the link's body is where the last step put it (the applied posture, jointPositions())
  const btTransform link_world = link.getWorldTransform();
  const btTransform disk_world = disk.getWorldTransform();
  // pivot at the tool point, both frames with the disk's orientation: today's relative pose
  btTransform frame_a(link_world.getBasis().transpose() * disk_world.getBasis(),
                      link_world.inverse() * bt(pivot));
  btTransform frame_b(btMatrix3x3::getIdentity(), disk_world.inverse() * bt(pivot));
  auto grasp = std::make_unique<btFixedConstraint>(link, disk, frame_a, frame_b);
  // as the multibody's grasp limits its impulse: past it the cup lets go (and the executor
  // sees the object leave the cup)
  grasp->setBreakingImpulseThreshold(50.0);
  // the link is kinematic: no collisions to switch off between the pair, the mask does it
  w.world->addConstraint(grasp.get(), true);
  w.fixed_grasps.push_back(std::move(grasp));
  disk.setActivationState(DISABLE_DEACTIVATION);
  // no contacts between the held disk and the robot
  btBroadphaseProxy* proxy = disk.getBroadphaseHandle();
  proxy->m_collisionFilterMask = kGroupTable | kGroupDisk;
  w.world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(proxy, &w.dispatcher);
  held_.emplace_back(model_link, static_cast<int>(i));
}

int World::held() const { return held_.empty() ? -1 : held_.front().second; }

int World::heldBy(int link) const {
  for (const auto& h : held_)
    if (h.first == link) return h.second;
  return -1;
}

void World::moveDisk(std::size_t i, const Eigen::Vector2d& xy) {
  btRigidBody& disk = *impl_->disks.at(i);
  btTransform t = disk.getWorldTransform();
  t.setOrigin(btVector3(xy.x(), xy.y(), t.getOrigin().z()));
  disk.setWorldTransform(t);
  if (disk.getMotionState()) disk.getMotionState()->setWorldTransform(t);
  disk.setInterpolationWorldTransform(t);
  disk.setLinearVelocity(btVector3(0, 0, 0));
  disk.setAngularVelocity(btVector3(0, 0, 0));
  disk.forceActivationState(ACTIVE_TAG);
  disk.activate(true);
}

void World::release() {
  while (!held_.empty()) release(static_cast<std::size_t>(held_.front().second));
}

void World::release(std::size_t i) {
  std::size_t g = 0;
  while (g < held_.size() && held_[g].second != static_cast<int>(i)) ++g;
  if (g == held_.size()) return;
  Impl& w = *impl_;
  btRigidBody& disk = *w.disks.at(i);
  if (kinematic()) {
    w.world->removeConstraint(w.fixed_grasps[g].get());
    w.fixed_grasps.erase(w.fixed_grasps.begin() + static_cast<std::ptrdiff_t>(g));
    held_.erase(held_.begin() + static_cast<std::ptrdiff_t>(g));
    disk.forceActivationState(ACTIVE_TAG);
    disk.getBroadphaseHandle()->m_collisionFilterMask = kMaskDisk;
    return;
  }
  w.world->removeMultiBodyConstraint(w.grasps[g].get());
  w.grasps.erase(w.grasps.begin() + static_cast<std::ptrdiff_t>(g));
  held_.erase(held_.begin() + static_cast<std::ptrdiff_t>(g));
  disk.setFlags(disk.getFlags() & ~BT_DISABLE_WORLD_GRAVITY);
  disk.setGravity(btVector3(0, 0, -def_.gravity));
  disk.forceActivationState(ACTIVE_TAG);
  disk.getBroadphaseHandle()->m_collisionFilterMask = kMaskDisk;
}

std::vector<Contact> World::contacts(double max_distance) const {
  std::vector<Contact> out;
  btCollisionDispatcher& d = impl_->dispatcher;
  for (int m = 0; m < d.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = d.getManifoldByIndexInternal(m);
    double closest = 1e9;
    for (int k = 0; k < manifold->getNumContacts(); ++k)
      closest = std::min<double>(closest, manifold->getContactPoint(k).getDistance());
    if (manifold->getNumContacts() == 0 || closest > max_distance) continue;
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    Contact c{static_cast<Contact::Kind>(a->getUserIndex()), static_cast<Contact::Kind>(b->getUserIndex()),
              a->getUserIndex2(), b->getUserIndex2(), closest};
    out.push_back(c);
  }
  return out;
}

}  // namespace rearrange::sim
