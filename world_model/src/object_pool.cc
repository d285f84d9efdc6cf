#include "vgrasp/world_model/object_pool.h"

#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <set>

#include "vgrasp/core/error.h"
#include "vgrasp/core/path_check.h"
#include "vgrasp/world_model/yaml_input.h"

namespace fs = std::filesystem;

namespace vgrasp::world_model {

double Primitive::volume() const {
  const auto& s = size;
  switch (type) {
    case Type::Box:
      return 8.0 * s.x() * s.y() * s.z();
    case Type::Sphere:
      return 4.0 / 3.0 * M_PI * s.x() * s.x() * s.x();
    case Type::Cylinder:
      return M_PI * s.x() * s.x() * 2.0 * s.y();
    case Type::Capsule:
      return M_PI * s.x() * s.x() * 2.0 * s.y() + 4.0 / 3.0 * M_PI * s.x() * s.x() * s.x();
    case Type::Ellipsoid:
      return 4.0 / 3.0 * M_PI * s.x() * s.y() * s.z();
  }
  return 0.0;
}

double ObjectSpec::bounding_radius() const {
  double r = 0.0;
  for (const auto& p : parts) {
    double ext = 0.0;
    switch (p.type) {
      case Primitive::Type::Box:
        ext = p.size.norm();
        break;
      case Primitive::Type::Sphere:
        ext = p.size.x();
        break;
      case Primitive::Type::Cylinder:
        ext = std::hypot(p.size.x(), p.size.y());
        break;
      case Primitive::Type::Capsule:
        ext = p.size.x() + p.size.y();
        break;
      case Primitive::Type::Ellipsoid:
        ext = p.size.maxCoeff();
        break;
    }
    r = std::max(r, p.T_obj_part.translation().norm() + ext);
  }
  for (size_t i = 0; i + 2 < mesh.vertices.size(); i += 3)
    r = std::max(
        r,
        double(
            Eigen::Vector3f(mesh.vertices[i], mesh.vertices[i + 1], mesh.vertices[i + 2]).norm()));
  return r > 0.0 ? r : 0.05;  // MJCF objects: a conservative default
}

const ObjectSpec& ObjectPool::find(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return o;
  throw input_error(file, "objects", "unknown object name '" + name + "'");
}

MeshData load_mesh(const std::string& path, double scale) {
  if (const std::string why = why_missing(path); !why.empty())
    throw input_error(path, "", "mesh file " + why);
  Assimp::Importer imp;
  const aiScene* sc = imp.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                             aiProcess_PreTransformVertices);
  if (!sc || !sc->mRootNode || sc->mNumMeshes == 0)
    throw input_error(path, "",
                      std::string("assimp cannot read this mesh: ") + imp.GetErrorString());
  MeshData md;
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* m = sc->mMeshes[mi];
    const int base = static_cast<int>(md.vertices.size() / 3);
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      md.vertices.push_back(static_cast<float>(m->mVertices[v].x * scale));
      md.vertices.push_back(static_cast<float>(m->mVertices[v].y * scale));
      md.vertices.push_back(static_cast<float>(m->mVertices[v].z * scale));
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      if (m->mFaces[f].mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k)
        md.faces.push_back(base + static_cast<int>(m->mFaces[f].mIndices[k]));
    }
  }
  if (md.faces.empty() || md.vertices.size() < 12)
    throw input_error(path, "", "mesh has no triangles (need a closed surface of >= 4 vertices)");
  for (size_t i = 0; i < md.vertices.size(); ++i)
    if (!std::isfinite(md.vertices[i]))
      throw input_error(
          path, "",
          "vertex " + std::to_string(i / 3) + " is not finite (NaN or infinite coordinates)");
  for (int v : md.faces)
    if (v < 0 || v >= static_cast<int>(md.vertices.size() / 3))
      throw input_error(
          path, "",
          "a face refers to vertex " + std::to_string(v) + ", which the mesh does not have");
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (size_t i = 0; i < md.vertices.size(); i += 3) {
    Eigen::Vector3f p(md.vertices[i], md.vertices[i + 1], md.vertices[i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3f c = 0.5f * (lo + hi);
  for (size_t i = 0; i < md.vertices.size(); i += 3)
    for (int k = 0; k < 3; ++k) md.vertices[i + k] -= c[k];
  return md;
}

namespace {

Primitive::Type parse_type(const std::string& s, const std::string& file,
                           const std::string& field) {
  if (s == "box") return Primitive::Type::Box;
  if (s == "sphere") return Primitive::Type::Sphere;
  if (s == "cylinder") return Primitive::Type::Cylinder;
  if (s == "capsule") return Primitive::Type::Capsule;
  if (s == "ellipsoid") return Primitive::Type::Ellipsoid;
  throw input_error(
      file, field,
      "unknown type '" + s + "' (expected box, sphere, cylinder, capsule, ellipsoid, ring)");
}

size_t size_count(Primitive::Type t) {
  switch (t) {
    case Primitive::Type::Sphere:
      return 1;
    case Primitive::Type::Cylinder:
    case Primitive::Type::Capsule:
      return 2;
    default:
      return 3;
  }
}

// A ring of `segments` boxes (tape roll, bowl wall): radius to the wall's mid-surface, wall
// thickness, height; `tilt` leans each segment outward (rad), making a bowl.
void expand_ring(const YAML::Node& n, const std::string& file, const std::string& field,
                 const Eigen::Isometry3d& T, std::vector<Primitive>& out) {
  const double radius = yu::positive(n, "radius", file, field);
  const double thick = yu::positive(n, "thickness", file, field);
  const double height = yu::positive(n, "height", file, field);
  const int segs = yu::get_int(n, "segments", file, field, 10);
  const double tilt = yu::get_double(n, "tilt", file, field, 0.0);
  if (segs < 3 || segs > 64) throw input_error(file, field + ".segments", "expected 3..64");
  const double chord = 2.0 * (radius + thick / 2) * std::tan(M_PI / segs);
  for (int i = 0; i < segs; ++i) {
    const double a = 2.0 * M_PI * i / segs;
    Primitive p;
    p.type = Primitive::Type::Box;
    p.size = {thick / 2, chord / 2, height / 2};
    Eigen::Isometry3d Ts = Eigen::Isometry3d::Identity();
    Ts.rotate(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
    Ts.translate(Eigen::Vector3d(radius, 0, 0));
    Ts.rotate(Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()));
    p.T_obj_part = T * Ts;
    out.push_back(p);
  }
}

}  // namespace

static ObjectPool pool_from_yaml(const std::string& path);

ObjectPool load_pool(const std::string& path) {
  return reading_yaml(path, [&] { return pool_from_yaml(path); });
}

static ObjectPool pool_from_yaml(const std::string& path) {
  ObjectPool pool;
  pool.file = path;
  YAML::Node root = load_yaml_map(path, "object pool");
  check_keys(root, path, "", {"objects"});
  const YAML::Node objs = root["objects"];
  if (!objs || !objs.IsSequence() || objs.size() == 0)
    throw input_error(path, "objects", "expected a non-empty list of objects");
  const fs::path dir = fs::path(path).parent_path();
  std::set<std::string> names;
  for (size_t i = 0; i < objs.size(); ++i) {
    const YAML::Node o = objs[i];
    const std::string field = "objects[" + std::to_string(i) + "]";
    if (!o.IsMap())
      throw input_error(path, field, "expected a map with name, mass, parts/mesh/mjcf");
    check_keys(o, path, field,
               {"name", "mass", "friction", "rgba", "parts", "mesh", "scale", "mjcf"});
    ObjectSpec s;
    s.source = path + ": " + field;
    s.name = yu::get_string(o, "name", path, field);
    if (s.name.empty() || s.name.find_first_of(" \t\"<>&") != std::string::npos)
      throw input_error(path, field + ".name",
                        "expected a non-empty name without spaces or quotes");
    if (!names.insert(s.name).second)
      throw input_error(path, field + ".name", "duplicate object name '" + s.name + "'");
    const std::string f = field + " (" + s.name + ")";
    s.mass = yu::positive(o, "mass", path, f);
    if (s.mass > 1.0) throw input_error(path, f + ".mass", "expected kilograms (<= 1 kg)");
    s.friction = yu::get_double(o, "friction", path, f, 0.8);
    if (!(s.friction > 0.0 && s.friction < 5.0))
      throw input_error(path, f + ".friction", "expected a sliding friction in (0, 5)");
    if (o["rgba"]) {
      auto v = yu::get_vec(o, "rgba", path, f, 4);
      for (int k = 0; k < 4; ++k) s.rgba[k] = static_cast<float>(v[k]);
    }
    const int sources = !!o["parts"] + !!o["mesh"] + !!o["mjcf"];
    if (sources != 1)
      throw input_error(path, f, "expected exactly one of 'parts', 'mesh' or 'mjcf'");
    if (o["parts"]) {
      const YAML::Node parts = o["parts"];
      if (!parts.IsSequence() || parts.size() == 0)
        throw input_error(path, f + ".parts", "expected a non-empty list of primitives");
      for (size_t k = 0; k < parts.size(); ++k) {
        const std::string pf = f + ".parts[" + std::to_string(k) + "]";
        const YAML::Node p = parts[k];
        const std::string type = yu::get_string(p, "type", path, pf);
        if (type == "ring")
          check_keys(p, path, pf,
                     {"type", "pos", "euler", "radius", "thickness", "height", "segments", "tilt"});
        else
          check_keys(p, path, pf, {"type", "pos", "euler", "size"});
        Eigen::Isometry3d T = yu::get_pose(p, path, pf);
        if (type == "ring") {
          expand_ring(p, path, pf, T, s.parts);
          continue;
        }
        Primitive prim;
        prim.type = parse_type(type, path, pf + ".type");
        const size_t n = size_count(prim.type);
        auto sz = yu::get_vec(p, "size", path, pf, n);
        for (size_t j = 0; j < n; ++j) {
          if (!(sz[j] > 0.0 && sz[j] < 0.5))
            throw input_error(path, pf + ".size", "expected sizes in metres, each in (0, 0.5)");
          prim.size[j] = sz[j];
        }
        prim.T_obj_part = T;
        s.parts.push_back(prim);
      }
    } else if (o["mesh"]) {
      const fs::path mp = dir / yu::get_string(o, "mesh", path, f);
      const double scale = yu::get_double(o, "scale", path, f, 1.0);
      if (!(scale > 0.0)) throw input_error(path, f + ".scale", "expected a positive scale");
      s.mesh = load_mesh(mp.string(), scale);
    } else {
      const fs::path mp = dir / yu::get_string(o, "mjcf", path, f);
      if (const std::string why = why_missing(mp.string()); !why.empty())
        throw input_error(path, f + ".mjcf", "file " + why + ": " + mp.string());
      s.mjcf_file = fs::absolute(mp).lexically_normal().string();
      // Compile it alone now, so a broken file is named here and not deep inside a round.
      char err[1024] = "";
      mjModel* m = mj_loadXML(s.mjcf_file.c_str(), nullptr, err, sizeof err);
      if (!m) throw input_error(s.mjcf_file, "", std::string("MuJoCo rejected the MJCF: ") + err);
      const int body = mj_name2id(m, mjOBJ_BODY, s.name.c_str());
      const bool free =
          body >= 0 && m->body_jntadr[body] >= 0 && m->jnt_type[m->body_jntadr[body]] == mjJNT_FREE;
      mj_deleteModel(m);
      if (!free)
        throw input_error(s.mjcf_file, "",
                          "expected a body named '" + s.name + "' with a free joint");
    }
    pool.objects.push_back(std::move(s));
  }
  return pool;
}

}  // namespace vgrasp::world_model
