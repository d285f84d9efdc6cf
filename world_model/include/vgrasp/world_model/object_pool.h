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

// One geom of an object read from a published MJCF model (object_import.h), in the object frame.
// `collision`: it collides (contype or conaffinity set), so the physics and the depth cameras use
// it; otherwise it is visual only, drawn in RGB pictures and nowhere else.
struct ObjectGeom {
  enum class Type { Box, Sphere, Cylinder, Capsule, Ellipsoid, Mesh };
  Type type = Type::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // MuJoCo's convention (Primitive::size)
  Eigen::Isometry3d T_obj_geom = Eigen::Isometry3d::Identity();
  int mesh = -1;  // index into ImportedObject::meshes for Type::Mesh
  bool collision = true;
  std::array<float, 4> rgba{0.8f, 0.5f, 0.2f, 1.f};
  double friction = 1.0;  // the file's sliding coefficient
};

// What was found in an object's model file, and what of it vgrasp uses (vgrasp objects check).
struct ImportedObject {
  std::string body;  // the file's body that became the object
  std::vector<ObjectGeom> geoms;
  std::vector<MeshData> meshes;  // object frame, metres, the entry's scale applied
  double file_mass = 0;          // kg: the body's subtree mass as MuJoCo compiles the file, scaled
  int bodies = 1;                // bodies in that subtree (welded into one rigid object)
  int joints = 0;                // joints in it (a free one is added; the rest are dropped)
  int textures = 0;              // textured materials (not carried over: colours only)
  int collision_geoms() const;
  int visual_geoms() const;
  // Axis-aligned bounds and extent of the collision geoms in the object frame (m).
  Eigen::AlignedBox3d bounds() const;
  Eigen::Vector3d extent() const;
};

struct ObjectSpec {
  std::string name;
  double mass = 0.03;     // kg
  double friction = 0.8;  // sliding coefficient
  std::array<float, 4> rgba{0.8f, 0.5f, 0.2f, 1.f};
  std::vector<Primitive> parts;  // primitive objects
  MeshData mesh;                 // mesh objects (collision = its convex hull)
  std::string mjcf_file;         // MJCF objects: absolute path of the file
  ImportedObject imported;       // MJCF objects: the file's geoms as vgrasp uses them
  std::string source;            // "pool.yaml: objects[3]" for error messages
  // Where mass, friction and colour came from ("pool" or "file"; MJCF and folder objects may
  // take the file's own): printed by `vgrasp objects check`.
  std::string mass_from = "pool", friction_from = "pool", rgba_from = "pool";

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

// Loads a pool YAML file (format in models/objects/README.md), or a folder of published objects
// (each subfolder's MJCF model, each mesh file; load_folder_objects). Throws vgrasp::Error naming
// the file and the field for every malformed entry, unknown type, unreadable mesh or missing MJCF
// file.
ObjectPool load_pool(const std::string& path);

// Reads a mesh file through assimp (OBJ, STL, PLY, ...), scaled to metres and centred on its
// bounding-box centre. Throws naming the file if assimp cannot read it or it has no triangles.
MeshData load_mesh(const std::string& path, double scale);

// Volume enclosed by a closed triangle mesh (m^3; the divergence theorem, orientation-free).
double mesh_volume(const MeshData& m);

// The MuJoCo groups of imported objects' geoms: collision geoms of an object that also has visual
// geoms are seen by the depth cameras only (group 1), its visual geoms by RGB pictures only (5);
// the geoms of an object without visual geoms are in group 0, seen by both.
constexpr int kDepthOnlyGroup = 1;
constexpr int kPictureOnlyGroup = 5;

}  // namespace vgrasp::world_model
