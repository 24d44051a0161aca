#include "world/world.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>

#include "se3/se3.h"

namespace d6sim {

// ---------------------------------------------------------------- Rig

Rig::Rig(World &w, const RigConfig &cfg)
    : w_(w), cfg_(cfg), arm_(cfg.arm, cfg.flange0), enc_(cfg.compliance.d6, cfg.encoder_noise_counts, cfg.seed),
      sensing_(make_sensing(cfg.sensing, cfg.compliance.d6)) {
  if (d6_params_validate(&cfg_.compliance.d6) != D6_OK)
    throw std::invalid_argument(cfg_.name + ": invalid Delta6 parameters");
  if (!(cfg_.tcp_mass_kg > 0) || !(cfg_.tcp_inertia_kgm2 > 0) || !(cfg_.tip_radius_m > 0))
    throw std::invalid_argument(cfg_.name + ": tcp mass, inertia and tip radius must be > 0");
  body_ = dBodyCreate(w_.world_);
  dMass m;
  dMassSetZero(&m);
  m.mass = cfg_.tcp_mass_kg;
  m.I[0] = m.I[5] = m.I[10] = cfg_.tcp_inertia_kgm2;  // dMatrix3 is 3×4 row-major
  dBodySetMass(body_, &m);
  const Vec6 tcp0 = pose_compose(cfg_.flange0, neutral_pose(cfg_.compliance.d6));
  dBodySetPosition(body_, tcp0[0], tcp0[1], tcp0[2]);
  const Mat3 R = rot_from_rpy(tcp0.tail<3>());
  dMatrix3 Rm;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Rm[4 * i + j] = R(i, j);
    Rm[4 * i + 3] = 0.0;
  }
  dBodySetRotation(body_, Rm);
  dBodySetGyroscopicMode(body_, 0);
  space_ = dSimpleSpaceCreate(nullptr);
  tip_ = dCreateSphere(space_, cfg_.tip_radius_m);
  dGeomSetBody(tip_, body_);
  dGeomSetOffsetPosition(tip_, 0.0, 0.0, -cfg_.tip_radius_m);
  after_step(0);
}

Vec6 Rig::tcp_pose() const {
  const dReal *p = dBodyGetPosition(body_);
  const dReal *r = dBodyGetRotation(body_);
  Mat3 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = r[4 * i + j];
  Vec6 x;
  x << p[0], p[1], p[2], rpy_from_rot(R);
  return x;
}

Vec6 Rig::tcp_twist() const {
  const dReal *v = dBodyGetLinearVel(body_);
  const dReal *w = dBodyGetAngularVel(body_);
  Vec6 t;
  t << v[0], v[1], v[2], w[0], w[1], w[2];
  return t;
}

Vec6 Rig::tcp_rel_pose_true() const { return pose_between(arm_.pose(), tcp_pose()); }

void Rig::clamp() {
  if (clamp_) return;
  clamp_ = dJointCreateFixed(w_.world_, nullptr);
  dJointAttach(clamp_, body_, nullptr);
  dJointSetFixed(clamp_);
}

void Rig::add_plate(const PlateConfig &p) {
  if (plate_) throw std::logic_error(cfg_.name + ": plate already present");
  if (!(p.stiffness_npm > 0) || !(p.damping_nspm >= 0) || !(p.mu >= 0) || !std::isfinite(p.z_m))
    throw std::invalid_argument(cfg_.name + ": bad plate parameters");
  plate_cfg_ = p;
  // Plane a·x = d with its normal pointing into the free side (towards the flange).
  plate_ = dCreatePlane(space_, 0.0, 0.0, -1.0, -p.z_m);
}

void Rig::apply_forces() {
  const Vec6 fl = arm_.pose();
  const Vec6 tcp = tcp_pose();
  const Vec6 rel = pose_between(fl, tcp);
  SpringState s = spring_state(cfg_.compliance.d6, rel.data());
  if (s.status != D6_OK) {
    ++ik_failures_;
    s.wrench_tcp = last_good_wrench_;  // hold the last spring wrench rather than let go
  } else {
    last_good_wrench_ = s.wrench_tcp;
  }
  spring_ = s;
  // The springs push on the TCP with −W (W holds the deflection), TCP frame → G.
  const Mat3 R_GT = rot_from_rpy(tcp.tail<3>());
  Vec3 f = -(R_GT * s.wrench_tcp.head<3>());
  Vec3 m = -(R_GT * s.wrench_tcp.tail<3>());
  // Small viscous damping on the TCP velocity relative to the flange.
  const Vec3 wf = omega_from_rates(fl.tail<3>(), arm_.rate().tail<3>());
  const Vec3 r = tcp.head<3>() - fl.head<3>();
  const Vec3 vf_at_tcp = arm_.rate().head<3>() + wf.cross(r);
  const Vec6 tw = tcp_twist();
  f -= cfg_.compliance.damping_lin_ns_per_m * (tw.head<3>() - vf_at_tcp);
  m -= cfg_.compliance.damping_ang_nms_per_rad * (tw.tail<3>() - wf);
  f += ext_.head<3>();
  m += ext_.tail<3>();
  dBodyAddForce(body_, f[0], f[1], f[2]);
  dBodyAddTorque(body_, m[0], m[1], m[2]);
}

void Rig::after_step(int64_t t_ns) {
  const Vec6 rel = tcp_rel_pose_true();
  double theta[D6_JOINTS];
  if (d6_ik(&cfg_.compliance.d6, rel.data(), theta) == D6_OK) {
    enc_.counts(theta, counts_);
    sample_ = sensing_->process(t_ns, counts_);
  } else {
    sample_.t_ns = t_ns;
    sample_.valid = false;
    sample_.status = D6_ERR_UNREACHABLE;
  }
  if (!sample_.valid) ++invalid_samples_;
}

// ---------------------------------------------------------------- World

namespace {
std::once_flag g_ode_once;
}

World::World(double dt_s) : dt_(dt_s) {
  if (!(dt_s > 0) || dt_s > 0.01) throw std::invalid_argument("world: dt must be in (0, 10 ms]");
  std::call_once(g_ode_once, [] { dInitODE2(0); });
  dt_ns_ = static_cast<int64_t>(std::llround(dt_s * 1e9));
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, 0);
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-9);
  contacts_ = dJointGroupCreate(0);
  feedback_.reserve(64);
}

World::~World() {
  for (auto &r : rigs_) {
    if (r->plate_) dGeomDestroy(r->plate_);
    dGeomDestroy(r->tip_);
    dSpaceDestroy(r->space_);
  }
  rigs_.clear();
  dJointGroupDestroy(contacts_);
  dWorldDestroy(world_);
}

Rig &World::add_rig(const RigConfig &cfg) {
  rigs_.emplace_back(new Rig(*this, cfg));
  return *rigs_.back();
}

void World::near_cb(void *data, dGeomID a, dGeomID b) {
  World *w = static_cast<World *>(data);
  Rig *rig = w->colliding_;
  dContactGeom cg[4];
  const int n = dCollide(a, b, 4, cg, sizeof(dContactGeom));
  const double h = w->dt_;
  const double k = rig->plate_cfg_.stiffness_npm, c = rig->plate_cfg_.damping_nspm;
  for (int i = 0; i < n; ++i) {
    dContact ct{};
    ct.geom = cg[i];
    ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    ct.surface.mu = rig->plate_cfg_.mu;
    ct.surface.soft_erp = h * k / (h * k + c);
    ct.surface.soft_cfm = 1.0 / (h * k + c);
    dJointID j = dJointCreateContact(w->world_, w->contacts_, &ct);
    dJointAttach(j, dGeomGetBody(cg[i].g1), dGeomGetBody(cg[i].g2));
    if (w->feedback_.size() < w->feedback_.capacity()) {
      w->feedback_.push_back(dJointFeedback{});
      w->feedback_rig_.push_back(rig);
      w->feedback_tcp_is_1_.push_back(dGeomGetBody(cg[i].g1) == rig->body_);
      dJointSetFeedback(j, &w->feedback_.back());
    }
  }
}

void World::step() {
  for (auto &r : rigs_) {
    r->arm_.step(t_ns_, dt_);
    r->apply_forces();
  }
  feedback_.clear();
  feedback_rig_.clear();
  feedback_tcp_is_1_.clear();
  for (auto &r : rigs_) {
    if (!r->plate_) continue;
    colliding_ = r.get();
    dSpaceCollide(r->space_, this, &World::near_cb);
  }
  dWorldStep(world_, dt_);
  for (auto &r : rigs_) r->contact_.setZero();
  for (size_t i = 0; i < feedback_.size(); ++i) {
    Rig *r = feedback_rig_[i];
    const dJointFeedback &fb = feedback_[i];
    // f1/t1 act on body 1, f2/t2 on body 2; the plane has no body.
    const bool one = feedback_tcp_is_1_[i];
    r->contact_.head<3>() += one ? Vec3(fb.f1[0], fb.f1[1], fb.f1[2]) : Vec3(fb.f2[0], fb.f2[1], fb.f2[2]);
    r->contact_.tail<3>() += one ? Vec3(fb.t1[0], fb.t1[1], fb.t1[2]) : Vec3(fb.t2[0], fb.t2[1], fb.t2[2]);
  }
  dJointGroupEmpty(contacts_);
  t_ns_ += dt_ns_;
  for (auto &r : rigs_) r->after_step(t_ns_);
}

}  // namespace d6sim
