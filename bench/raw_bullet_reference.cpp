#include "raw_bullet_reference.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "rearrange/sim/world.h"

extern btScalar gDbvtMargin;
extern btScalar gDeactivationTime;

namespace rearrange::bench_support {

double rawBulletSeconds(const tabletop::Instance& instance, double world_scale, long steps) {
  const sim::WorldDef def;  // the values an episode's world starts from
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  gDbvtMargin = def.broadphase_margin;
  // Bullet's default sleep delay (a kinematic episode's World leaves 0.5 s behind); with nothing
  // to wake them the disks sleep after it either way
  gDeactivationTime = 2.0;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setForceUpdateAllAabbs(false);
  world.getDispatchInfo().m_deterministicOverlappingPairs = true;
  world.setGravity(btVector3(0, 0, -def.gravity));

  const double w = instance.table().width * world_scale, d = instance.table().height * world_scale;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  shapes.push_back(std::make_unique<btBoxShape>(btVector3(w / 2, d / 2, def.table_thickness / 2)));
  btRigidBody::btRigidBodyConstructionInfo table(0, nullptr, shapes.back().get());
  table.m_startWorldTransform.setIdentity();
  table.m_startWorldTransform.setOrigin(btVector3(w / 2, d / 2, -def.table_thickness / 2));
  table.m_friction = def.table_friction;
  bodies.push_back(std::make_unique<btRigidBody>(table));
  world.addRigidBody(bodies.back().get());
  for (std::size_t i = 0; i < instance.size(); ++i) {
    const double r = instance.radius(i) * world_scale;
    shapes.push_back(std::make_unique<btCylinderShapeZ>(btVector3(r, r, def.disk_height / 2)));
    const double mass = def.disk_density * M_PI * r * r * def.disk_height;
    btVector3 inertia;
    shapes.back()->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo disk(mass, nullptr, shapes.back().get(), inertia);
    disk.m_startWorldTransform.setIdentity();
    const tabletop::Vec2 xy = instance.disk(i).start * world_scale;
    disk.m_startWorldTransform.setOrigin(btVector3(xy.x(), xy.y(), def.disk_height / 2));
    disk.m_friction = def.disk_friction;
    disk.m_linearSleepingThreshold = 0.001;
    disk.m_angularSleepingThreshold = 0.01;
    bodies.push_back(std::make_unique<btRigidBody>(disk));
    world.addRigidBody(bodies.back().get());
  }
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) world.stepSimulation(def.time_step, 0, def.time_step);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (auto& b : bodies) world.removeRigidBody(b.get());
  return seconds;
}

}  // namespace rearrange::bench_support
