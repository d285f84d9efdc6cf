#include "vgrasp/sim/world.h"

#include <mujoco/mujoco.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mjcf_text.h"
#include "vgrasp/core/error.h"
#include "vgrasp/core/random.h"

namespace fs = std::filesystem;

namespace vgrasp::sim {

namespace {

// Random streams of a round: one per purpose, so adding draws to one never shifts another.
enum Stream : uint64_t { kBackground = 1, kSelection = 2, kDrop = 3 };

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// A temporary folder removed on scope exit (the composed MJCF lives there only while compiling).
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "vgrasp-mjcf-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw Error("cannot create a temporary folder for the scene MJCF");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw input_error(path, "", "cannot read file");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

mjModel* load_mjcf(const std::string& path, const std::string& what) {
  char err[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  if (!m) throw input_error(what, "", std::string("MuJoCo rejected the MJCF: ") + err);
  return m;
}

Eigen::Quaterniond random_rotation(Rng& r) {
  // Shoemake's uniform random unit quaternion.
  const double u1 = r.uniform(), u2 = r.uniform() * 2 * M_PI, u3 = r.uniform() * 2 * M_PI;
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
}

const char* type_name(Primitive::Type t) {
  switch (t) {
    case Primitive::Type::Box:
      return "box";
    case Primitive::Type::Sphere:
      return "sphere";
    case Primitive::Type::Cylinder:
      return "cylinder";
    case Primitive::Type::Capsule:
      return "capsule";
    case Primitive::Type::Ellipsoid:
      return "ellipsoid";
  }
  return "box";
}

struct BlockGeom {
  Eigen::Vector3d center, half;
};

// Fig. 12 (a) steps: each grid cell holds a stack of horizontal planks of random count;
// (b) pillars: each cell a block standing upright at a random height; (c) table top: nothing.
std::vector<BlockGeom> make_background(const SceneConfig& cfg, Rng& rng) {
  std::vector<BlockGeom> out;
  const auto& b = cfg.background;
  if (b.type == Background::Type::TableTop) return out;
  const double cx = cfg.field.x() / b.cells_x, cy = cfg.field.y() / b.cells_y;
  for (int i = 0; i < b.cells_x; ++i)
    for (int j = 0; j < b.cells_y; ++j) {
      const double x = -cfg.field.x() / 2 + (i + 0.5) * cx;
      const double y = -cfg.field.y() / 2 + (j + 0.5) * cy;
      if (b.type == Background::Type::Steps) {
        const int layers =
            b.min_layers + static_cast<int>(rng.below(b.max_layers - b.min_layers + 1));
        if (layers == 0) continue;
        const double h = layers * b.block.z();
        out.push_back(
            {{x, y, h / 2}, {std::min(b.block.x(), cx) / 2, std::min(b.block.y(), cy) / 2, h / 2}});
      } else {
        const double u = rng.uniform();
        const double h = rng.uniform(b.min_height, b.max_height);
        if (u < b.empty_probability) continue;
        // A small random offset in the cell, so pillar gaps vary between rounds.
        const double jx = rng.uniform(-0.25, 0.25) * std::max(0.0, cx - b.block.x());
        const double jy = rng.uniform(-0.25, 0.25) * std::max(0.0, cy - b.block.y());
        out.push_back({{x + jx, y + jy, h / 2}, {b.block.x() / 2, b.block.y() / 2, h / 2}});
      }
    }
  return out;
}

std::string object_xml(const ObjectSpec& o, std::string& assets) {
  using namespace mjcf;
  std::string rgba =
      num(o.rgba[0]) + " " + num(o.rgba[1]) + " " + num(o.rgba[2]) + " " + num(o.rgba[3]);
  // Torsional and rolling friction (condim 6) so round objects stop rolling as real ones do on
  // wood.
  std::string friction = num(o.friction) + " 0.005 0.0005";
  std::string s = "    <body name=\"" + o.name + "\" pos=\"0 0 -1\">\n      <freejoint name=\"" +
                  o.name + "\"/>\n";
  // Stiff contacts (5 ms time constant): the default 20 ms lets wedged objects sink millimetres
  // into each other and creep apart for seconds.
  const std::string geom_common =
      " condim=\"6\" solref=\"0.005 1\" solimp=\"0.95 0.99 0.001\" friction=\"" + friction +
      "\" rgba=\"" + rgba + "\"";
  if (o.kind() == ObjectSpec::Kind::Primitives) {
    double vol = 0;
    for (const auto& p : o.parts) vol += p.volume();
    const double density = o.mass / vol;  // overlap is counted twice; mass stays as specified
    for (size_t k = 0; k < o.parts.size(); ++k) {
      const auto& p = o.parts[k];
      const int n = p.type == Primitive::Type::Sphere ? 1
                    : (p.type == Primitive::Type::Cylinder || p.type == Primitive::Type::Capsule)
                        ? 2
                        : 3;
      std::string size = num(p.size[0]);
      for (int j = 1; j < n; ++j) size += " " + num(p.size[j]);
      s += "      <geom name=\"" + o.name + "/" + std::to_string(k) + "\" type=\"" +
           type_name(p.type) + "\" size=\"" + size + "\" " + pose_attrs(p.T_obj_part) +
           " density=\"" + num(density) + "\"" + geom_common + "/>\n";
    }
  } else {
    std::ostringstream v, f;
    for (size_t i = 0; i < o.mesh.vertices.size(); ++i) v << (i ? " " : "") << o.mesh.vertices[i];
    for (size_t i = 0; i < o.mesh.faces.size(); ++i) f << (i ? " " : "") << o.mesh.faces[i];
    assets += "    <mesh name=\"" + o.name + "_mesh\" vertex=\"" + v.str() + "\" face=\"" +
              f.str() + "\"/>\n";
    s += "      <geom name=\"" + o.name + "/0\" type=\"mesh\" mesh=\"" + o.name +
         "_mesh\" mass=\"" + num(o.mass) + "\"" + geom_common + "/>\n";
  }
  s += "    </body>\n";
  return s;
}

}  // namespace

struct World::Impl {
  SceneConfig cfg;
  const ObjectPool* pool = nullptr;
  uint64_t seed = 0;
  std::string xml;
  std::unique_ptr<mjModel, ModelDeleter> m;
  std::unique_ptr<mjData, DataDeleter> d;
  std::vector<PlacedObject> objects;
  std::vector<int> geom_object;  // per geom: 0 or object id
  std::vector<BlockGeom> blocks;
  SettleReport report;
  Rng drop_rng{0};
  int drops = 0;

  double top() const {
    double t = 0.0;
    for (const auto& b : blocks) t = std::max(t, b.center.z() + b.half.z());
    return t;
  }

  void drop(const PlacedObject& o, int slot) {
    const ObjectSpec& spec = pool->objects[o.pool_index];
    const double r = std::min(spec.bounding_radius(), 0.08);
    const double mx = std::max(0.0, cfg.field.x() / 2 - r),
                 my = std::max(0.0, cfg.field.y() / 2 - r);
    const double x = drop_rng.uniform(-mx, mx), y = drop_rng.uniform(-my, my);
    const double z = top() + cfg.settle.drop_clearance + r + slot * cfg.settle.drop_spacing;
    const Eigen::Quaterniond q = random_rotation(drop_rng);
    mjtNum* qp = d->qpos + o.qpos_adr;
    qp[0] = x;
    qp[1] = y;
    qp[2] = z;
    qp[3] = q.w();
    qp[4] = q.x();
    qp[5] = q.y();
    qp[6] = q.z();
    std::fill(d->qvel + o.qvel_adr, d->qvel + o.qvel_adr + 6, 0.0);
    ++drops;
  }

  bool in_field(const PlacedObject& o) const {
    const mjtNum* p = d->qpos + o.qpos_adr;
    return std::fabs(p[0]) <= cfg.field.x() / 2 && std::fabs(p[1]) <= cfg.field.y() / 2 &&
           p[2] > -0.01;
  }
};

World::World(const SceneConfig& cfg, const ObjectPool& pool, uint64_t seed, const WorldOptions& opt)
    : impl_(std::make_unique<Impl>()) {
  using namespace mjcf;
  auto& I = *impl_;
  I.cfg = cfg;
  I.pool = &pool;
  I.seed = seed;
  I.drop_rng = Rng(seed, kDrop);
  if (cfg.cameras.empty()) throw input_error(cfg.file, "cameras", "the rig has no camera");

  // The arm alone must load; its keyframe is dropped in the composed model (its qpos size would
  // not match once objects join), and the park pose comes from the rig instead.
  const std::string& robot_file = opt.free_hand ? cfg.hand_file : cfg.robot_file;
  {
    std::unique_ptr<mjModel, ModelDeleter> robot(load_mjcf(robot_file, robot_file));
    const char* body = opt.free_hand ? "kg2_hand" : "mico2_base";
    if (mj_name2id(robot.get(), mjOBJ_BODY, body) < 0 || (!opt.free_hand && robot->nq < 6))
      throw input_error(robot_file, "",
                        std::string("expected a body '") + body + "'" +
                            (opt.free_hand ? "" : " and >= 6 joints (the Mico2)"));
  }
  TempDir tmp;
  const std::string robot_copy = (tmp.path / "robot.xml").string();
  {
    std::string text = read_text(robot_file);
    const size_t a = text.find("<keyframe>"), b = text.find("</keyframe>");
    if (a != std::string::npos && b != std::string::npos && b > a)
      text.erase(a, b + std::string("</keyframe>").size() - a);
    std::ofstream(robot_copy) << text;
  }

  // Which objects: an explicit list, or `n` drawn without replacement (partial Fisher-Yates).
  std::vector<int> chosen;
  if (!opt.object_names.empty()) {
    for (const auto& name : opt.object_names) {
      const ObjectSpec& s = pool.find(name);
      const int idx = static_cast<int>(&s - pool.objects.data());
      if (std::find(chosen.begin(), chosen.end(), idx) != chosen.end())
        throw input_error(pool.file, "objects", "object '" + name + "' requested twice");
      chosen.push_back(idx);
    }
  } else {
    const int n = opt.num_objects >= 0 ? opt.num_objects : cfg.objects_per_round;
    if (n > static_cast<int>(pool.objects.size()))
      throw input_error(pool.file, "objects",
                        "pool has " + std::to_string(pool.objects.size()) +
                            " objects; the scene asks for " + std::to_string(n));
    std::vector<int> idx(pool.objects.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
    Rng sel(seed, kSelection);
    for (int i = 0; i < n; ++i) {
      const size_t j = i + sel.below(idx.size() - i);
      std::swap(idx[i], idx[j]);
      chosen.push_back(idx[i]);
    }
  }

  Rng bg_rng(seed, kBackground);
  I.blocks = make_background(cfg, bg_rng);

  int maxw = 640, maxh = 480;
  for (const auto& c : cfg.cameras) {
    maxw = std::max(maxw, c.width);
    maxh = std::max(maxh, c.height);
  }
  std::string assets, bodies, includes;
  for (int idx : chosen) {
    const ObjectSpec& o = pool.objects[idx];
    if (o.kind() == ObjectSpec::Kind::Mjcf) {
      // MuJoCo 2.2.2 resolves <include> relative to the main file, so user files are copied
      // beside it (their assets must be inline or absolute; see models/objects/README.md).
      const std::string copy = "object_" + o.name + ".xml";
      std::ofstream(tmp.path / copy) << read_text(o.mjcf_file);
      includes += "  <include file=\"" + copy + "\"/>\n";
    } else
      bodies += object_xml(o, assets);
  }
  std::ostringstream x;
  x << "<mujoco model=\"vgrasp_" << cfg.name << "\">\n"
    << "  <compiler angle=\"radian\" eulerseq=\"XYZ\" autolimits=\"true\"/>\n"
    // implicit integration is stable with the stiff finger contacts; elliptic cones and a high
    // impratio reduce creep of held objects (a starting recipe; the hold test of the arm issue
    // measures it).
    << "  <option timestep=\"" << num(cfg.timestep)
    << "\" integrator=\"implicit\" cone=\"elliptic\" impratio=\"10\"/>\n"
    << "  <size njmax=\"2000\" nconmax=\"500\"/>\n"
    << "  <visual>\n    <global offwidth=\"" << maxw << "\" offheight=\"" << maxh
    << "\"/>\n"
    // multisampling corrupts depth (dependency-measurements §2): keep it off.
    << "    <quality offsamples=\"0\"/>\n"
    << "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.5 0.5 0.5\"/>\n  </visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.72 0.72 0.70\" "
       "rgb2=\"0.62 0.62 0.60\" width=\"256\" height=\"256\"/>\n"
    << "    <material name=\"table\" texture=\"grid\" texrepeat=\"12 12\"/>\n"
    << "    <material name=\"wood\" rgba=\"0.76 0.60 0.38 1\"/>\n"
    << "    <material name=\"box\" rgba=\"0.25 0.45 0.70 1\"/>\n"
    << assets << opt.extra_assets << "  </asset>\n"
    << "  <include file=\"robot.xml\"/>\n"
    << includes << "  <worldbody>\n"
    << "    <light directional=\"true\" pos=\"0 0 2\" dir=\"0 0 -1\" diffuse=\"0.6 0.6 0.6\"/>\n"
    // A plane, not a box: MuJoCo's plane colliders give cylinders several contacts, where the
    // generic convex collider gives one and lets them rock.
    << "    <geom name=\"table\" type=\"plane\" size=\"" << num(cfg.table_half) << " "
    << num(cfg.table_half) << " 0.05\" material=\"table\"/>\n";
  for (size_t i = 0; i < I.blocks.size(); ++i)
    x << "    <geom name=\"block_" << i << "\" type=\"box\" size=\"" << vec(I.blocks[i].half)
      << "\" pos=\"" << vec(I.blocks[i].center)
      << "\" material=\"wood\" friction=\"0.6 0.005 0.0001\"/>\n";
  {
    const auto& b = cfg.box;
    const double hx = b.inner.x() / 2, hy = b.inner.y() / 2, hz = b.inner.z() / 2, w = b.wall / 2;
    const Eigen::Vector3d c = b.center;
    auto wall = [&](const char* n, Eigen::Vector3d p, Eigen::Vector3d h) {
      x << "    <geom name=\"box_" << n << "\" type=\"box\" size=\"" << vec(h) << "\" pos=\""
        << vec(c + p) << "\" material=\"box\"/>\n";
    };
    wall("bottom", {0, 0, w}, {hx + 2 * w, hy + 2 * w, w});
    wall("xp", {hx + w, 0, hz + 2 * w}, {w, hy + 2 * w, hz});
    wall("xn", {-hx - w, 0, hz + 2 * w}, {w, hy + 2 * w, hz});
    wall("yp", {0, hy + w, hz + 2 * w}, {hx, w, hz});
    wall("yn", {0, -hy - w, hz + 2 * w}, {hx, w, hz});
  }
  for (const auto& c : cfg.cameras) {
    // MuJoCo cameras look along -z with y up; the optical frame is that turned by pi about x.
    const Eigen::Isometry3d T = c.T_world_cam();
    const Eigen::Vector3d xr = T.linear().col(0), yu = -T.linear().col(1);
    x << "    <camera name=\"" << c.name << "\" pos=\"" << vec(c.position) << "\" xyaxes=\""
      << vec(xr) << " " << vec(yu) << "\" fovy=\"" << num(c.fovy * 180.0 / M_PI) << "\"/>\n";
  }
  x << "    <camera name=\"overview\" pos=\"-0.75 -0.75 0.85\" xyaxes=\"0.7071 -0.7071 0 0.38 0.38 "
       "0.84\" fovy=\"45\"/>\n";
  x << bodies << opt.extra_bodies << "  </worldbody>\n</mujoco>\n";
  I.xml = x.str();
  const std::string scene_path = (tmp.path / "scene.xml").string();
  std::ofstream(scene_path) << I.xml;
  {
    char err[1024] = "";
    mjModel* m = mj_loadXML(scene_path.c_str(), nullptr, err, sizeof err);
    if (!m) {
      std::string which = cfg.file;
      for (int idx : chosen)
        if (pool.objects[idx].kind() == ObjectSpec::Kind::Mjcf)
          which += " (with " + pool.objects[idx].mjcf_file + ")";
      throw input_error(which, "", std::string("MuJoCo rejected the composed scene: ") + err);
    }
    I.m.reset(m);
  }
  mjModel* m = I.m.get();
  // Depth precision: a near plane of 1 cm keeps the 24-bit buffer's error far below 1 mm at 1 m.
  m->vis.map.znear = 0.01 / m->stat.extent;
  m->vis.map.zfar = 10.0 / m->stat.extent;
  I.d.reset(mj_makeData(m));
  mjData* d = I.d.get();

  if (!opt.free_hand) {
    // Robot base where the rig puts it (Fig. 13: on X_f, 0.5 m from O_f).
    const int base = mj_name2id(m, mjOBJ_BODY, "mico2_base");
    const Eigen::Quaterniond qb(cfg.T_world_base.linear());
    for (int k = 0; k < 3; ++k) m->body_pos[3 * base + k] = cfg.T_world_base.translation()[k];
    m->body_quat[4 * base + 0] = qb.w();
    m->body_quat[4 * base + 1] = qb.x();
    m->body_quat[4 * base + 2] = qb.y();
    m->body_quat[4 * base + 3] = qb.z();
    for (int j = 0; j < 6; ++j) {
      const std::string jn = "joint_" + std::to_string(j + 1);
      const int jid = mj_name2id(m, mjOBJ_JOINT, jn.c_str());
      const int aid = mj_name2id(m, mjOBJ_ACTUATOR, jn.c_str());
      if (jid < 0 || aid < 0) throw input_error(cfg.robot_file, jn, "joint or actuator missing");
      d->qpos[m->jnt_qposadr[jid]] = cfg.park_qpos[j];
      d->ctrl[aid] = cfg.park_qpos[j];
    }
  }

  I.geom_object.assign(m->ngeom, 0);
  int id = 1;
  for (int idx : chosen) {
    PlacedObject o;
    o.name = pool.objects[idx].name;
    o.id = id++;
    o.pool_index = idx;
    o.body = mj_name2id(m, mjOBJ_BODY, o.name.c_str());
    if (o.body < 0)
      throw input_error(pool.objects[idx].source, "name",
                        "no body named '" + o.name + "' in the model");
    const int jadr = m->body_jntadr[o.body];
    if (jadr < 0 || m->jnt_type[jadr] != mjJNT_FREE)
      throw input_error(pool.objects[idx].source, "mjcf",
                        "body '" + o.name + "' needs a free joint");
    o.qpos_adr = m->jnt_qposadr[jadr];
    o.qvel_adr = m->jnt_dofadr[jadr];
    for (int g = 0; g < m->ngeom; ++g) {
      int b = m->geom_bodyid[g];
      while (b > 0 && b != o.body) b = m->body_parentid[b];
      if (b == o.body) I.geom_object[g] = o.id;
    }
    I.objects.push_back(o);
  }
  for (size_t i = 0; i < I.objects.size(); ++i) I.drop(I.objects[i], static_cast<int>(i));
  mj_forward(m, d);
  if (opt.settle) settle();
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const mjModel* World::model() const { return impl_->m.get(); }
mjData* World::data() const { return impl_->d.get(); }
const SceneConfig& World::config() const { return impl_->cfg; }
uint64_t World::seed() const { return impl_->seed; }
const std::string& World::mjcf() const { return impl_->xml; }
const std::vector<PlacedObject>& World::objects() const { return impl_->objects; }
const SettleReport& World::settle_report() const { return impl_->report; }
double World::background_top() const { return impl_->top(); }
bool World::object_in_field(const PlacedObject& o) const { return impl_->in_field(o); }

int World::object_of_geom(int geom) const {
  return geom >= 0 && geom < static_cast<int>(impl_->geom_object.size()) ? impl_->geom_object[geom]
                                                                         : 0;
}

Eigen::Isometry3d World::object_pose(const PlacedObject& o) const {
  const mjtNum* p = impl_->d->qpos + o.qpos_adr;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  T.linear() = Eigen::Quaterniond(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
  return T;
}

WorldState World::snapshot() const {
  const mjModel* m = impl_->m.get();
  const mjData* d = impl_->d.get();
  WorldState s;
  s.qpos.assign(d->qpos, d->qpos + m->nq);
  s.qvel.assign(d->qvel, d->qvel + m->nv);
  s.act.assign(d->act, d->act + m->na);
  s.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  s.mocap_pos.assign(d->mocap_pos, d->mocap_pos + 3 * m->nmocap);
  s.mocap_quat.assign(d->mocap_quat, d->mocap_quat + 4 * m->nmocap);
  s.time = d->time;
  return s;
}

void World::restore(const WorldState& s) {
  const mjModel* m = impl_->m.get();
  mjData* d = impl_->d.get();
  if (s.qpos.size() != static_cast<size_t>(m->nq) || s.qvel.size() != static_cast<size_t>(m->nv))
    throw Error("World::restore: the state belongs to another model");
  mj_resetData(m, d);  // clears warm starts and contact caches too
  std::copy(s.qpos.begin(), s.qpos.end(), d->qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), d->qvel);
  std::copy(s.act.begin(), s.act.end(), d->act);
  std::copy(s.ctrl.begin(), s.ctrl.end(), d->ctrl);
  std::copy(s.mocap_pos.begin(), s.mocap_pos.end(), d->mocap_pos);
  std::copy(s.mocap_quat.begin(), s.mocap_quat.end(), d->mocap_quat);
  d->time = s.time;
  mj_forward(m, d);
}

void World::set_object_pose(const PlacedObject& o, const Eigen::Isometry3d& T) {
  mjtNum* q = impl_->d->qpos + o.qpos_adr;
  const Eigen::Quaterniond r(T.linear());
  q[0] = T.translation().x();
  q[1] = T.translation().y();
  q[2] = T.translation().z();
  q[3] = r.w();
  q[4] = r.x();
  q[5] = r.y();
  q[6] = r.z();
  std::fill(impl_->d->qvel + o.qvel_adr, impl_->d->qvel + o.qvel_adr + 6, 0.0);
  mj_forward(impl_->m.get(), impl_->d.get());
}

int World::camera_id(const std::string& name) const {
  const int id = mj_name2id(impl_->m.get(), mjOBJ_CAMERA, name.c_str());
  if (id < 0) throw input_error(impl_->cfg.file, "cameras", "no camera named '" + name + "'");
  return id;
}

void World::settle() {
  auto& I = *impl_;
  const mjModel* m = I.m.get();
  mjData* d = I.d.get();
  const auto& st = I.cfg.settle;
  const double dt = m->opt.timestep;
  const int rest_steps = std::max(1, static_cast<int>(st.rest_time / dt));
  const int check_every = std::max(1, static_cast<int>(0.05 / dt));
  // The budget grows with every re-drop: each stray gets a fresh max_time to come to rest.
  double budget = st.max_time;
  // While settling, the objects' free joints get a little damping: MuJoCo's single-point
  // cylinder contacts let a lying cylinder rock for ever, which a hand-placed real object does
  // not. It is removed once everything rests, so grasps see undamped objects.
  struct Saved {
    int adr;
    mjtNum v;
  };
  std::vector<Saved> saved;
  for (const auto& o : I.objects)
    for (int k = 0; k < 6; ++k) {
      saved.push_back({o.qvel_adr + k, m->dof_damping[o.qvel_adr + k]});
      I.m->dof_damping[o.qvel_adr + k] = k < 3 ? st.linear_damping : st.angular_damping;
    }
  struct Restore {
    mjModel* m;
    std::vector<Saved>& s;
    ~Restore() {
      for (const auto& x : s) m->dof_damping[x.adr] = x.v;
    }
  } restore{I.m.get(), saved};
  std::vector<int> redrops(I.objects.size(), 0);
  int calm = 0;
  std::vector<Eigen::Vector3d> window_pos(I.objects.size(), Eigen::Vector3d::Constant(1e9));
  std::vector<Eigen::Quaterniond> window_rot(I.objects.size(), Eigen::Quaterniond::Identity());
  std::vector<uint8_t> moved(I.objects.size(), 1);
  ++I.report.attempts;
  for (long step = 0;; ++step) {
    if (step * dt > budget) {
      // Whatever still moves after max_time is picked up and dropped again, as an operator would.
      int slot = 0;
      for (size_t i = 0; i < I.objects.size(); ++i) {
        if (!moved[i]) continue;
        if (++redrops[i] > st.max_redrops) {
          const mjtNum* v = d->qvel + I.objects[i].qvel_adr;
          char b[160];
          std::snprintf(
              b, sizeof b, "object '%s' still moving (%.3f m/s) after %d re-drops (seed %llu)",
              I.objects[i].name.c_str(), std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]),
              st.max_redrops, static_cast<unsigned long long>(I.seed));
          throw Error(I.cfg.file + ": settle: " + b);
        }
        I.drop(I.objects[i], slot++);
        ++I.report.redrops;
      }
      mj_forward(m, d);
      budget = step * dt + st.max_time;
    }
    mj_step(m, d);
    I.report.sim_time += dt;
    if (step % check_every == 0) {
      // An object that left the field (rolled off the blocks, off the table) is dropped again
      // at once rather than waited for.
      int slot = 0;
      for (size_t i = 0; i < I.objects.size(); ++i) {
        if (I.in_field(I.objects[i])) continue;
        if (++redrops[i] > st.max_redrops)
          throw Error(I.cfg.file + ": settle: object '" + I.objects[i].name + "' left the field " +
                      std::to_string(st.max_redrops) + " times (seed " + std::to_string(I.seed) +
                      ")");
        I.drop(I.objects[i], slot++);
        ++I.report.redrops;
        budget = step * dt + st.max_time;
        calm = 0;
      }
      if (slot) mj_forward(m, d);
    }
    // At rest = no object moved more than rest_motion or turned more than rest_angle over the
    // last rest_time window. A position window, not an instantaneous speed:
    // MuJoCo 2.2.2's single-point cylinder contacts rock in place for ever at ~1 cm/s while the
    // object goes nowhere, which a camera cannot tell from rest.
    if (++calm >= rest_steps) {
      bool all = true;
      for (size_t i = 0; i < I.objects.size(); ++i) {
        const auto& o = I.objects[i];
        const mjtNum* p = d->qpos + o.qpos_adr;
        const Eigen::Vector3d pos(p[0], p[1], p[2]);
        const Eigen::Quaterniond q(p[3], p[4], p[5], p[6]);
        moved[i] = !((pos - window_pos[i]).norm() < st.rest_motion &&
                     q.angularDistance(window_rot[i]) < st.rest_angle);
        all = all && I.in_field(o) && !moved[i];
      }
      if (all && step > rest_steps) break;
      for (size_t i = 0; i < I.objects.size(); ++i) {
        const mjtNum* p = d->qpos + I.objects[i].qpos_adr;
        window_pos[i] = Eigen::Vector3d(p[0], p[1], p[2]);
        window_rot[i] = Eigen::Quaterniond(p[3], p[4], p[5], p[6]);
      }
      calm = 0;
    }
  }
  mj_forward(m, d);
}

double World::max_object_penetration() const {
  const mjModel* m = impl_->m.get();
  const mjData* d = impl_->d.get();
  double worst = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int a = object_of_geom(c.geom1), b = object_of_geom(c.geom2);
    if (a > 0 && b > 0 && a != b) worst = std::max(worst, -static_cast<double>(c.dist));
  }
  (void)m;
  return worst;
}

}  // namespace vgrasp::sim
