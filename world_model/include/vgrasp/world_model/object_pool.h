// The pool of graspable objects (paper §4.2: 10 of 34 per round). Each object is a name, a mass, a
// friction and a ground-truth shape: a union of MuJoCo primitives in the object frame, a mesh read
// through assimp, or an MJCF body of the user's. The primitive union is what later labels grasps.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace vgrasp::world_model {

// One convex part. `size` follows MuJoCo's geom convention: box = half extents (3), sphere =
// radius (1), cylinder and capsule = radius, half length (2), ellipsoid = semi-axes (3).
struct Primitive {
  enum class Type { Box, Sphere, Cylinder, Capsule, Ellipsoid };
  Type type = Type::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_obj_part = Eigen::Isometry3d::Identity();
  double volume() const;
};

struct MeshData {
  std::vector<float> vertices;  // x y z, object frame, metres (scale applied)
  std::vector<int> faces;       // triangle vertex indices
};

struct ObjectSpec {
  std::string name;
  double mass = 0.03;     // kg
  double friction = 0.8;  // sliding coefficient
  std::array<float, 4> rgba{0.8f, 0.5f, 0.2f, 1.f};
  std::vector<Primitive> parts;  // primitive objects
  MeshData mesh;                 // mesh objects (collision = its convex hull)
  std::string mjcf_file;         // MJCF objects: absolute path of the file
  std::string source;            // "pool.yaml: objects[3]" for error messages

  enum class Kind { Primitives, Mesh, Mjcf };
  Kind kind() const {
    return !mjcf_file.empty() ? Kind::Mjcf : !mesh.vertices.empty() ? Kind::Mesh : Kind::Primitives;
  }
  // Radius of a sphere about the object origin that holds the whole object.
  double bounding_radius() const;
};

struct ObjectPool {
  std::string file;
  std::vector<ObjectSpec> objects;
  const ObjectSpec& find(const std::string& name) const;  // throws naming the pool file
};

// Loads a pool YAML file (format in models/objects/README.md). Throws vgrasp::Error naming the file
// and the field for every malformed entry, unknown type, unreadable mesh or missing MJCF file.
ObjectPool load_pool(const std::string& path);

// Reads a mesh file through assimp (OBJ, STL, PLY, ...), scaled to metres and centred on its
// bounding-box centre. Throws naming the file if assimp cannot read it or it has no triangles.
MeshData load_mesh(const std::string& path, double scale);

}  // namespace vgrasp::world_model
