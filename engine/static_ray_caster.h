// Ray and occupancy queries against the static geometry (the ground, obstacle boxes and
// cylinders, OctoMap voxels), callable from any thread at any time, also while the Bullet
// partitions are being stepped: the caster keeps its own copy of the geometry in a bounding-volume
// hierarchy built once, and a query reads only that const data and its own stack. No query
// allocates. Bullet-free: it is what the aerodynamics (ground effect, a height per rotor) and the
// range sensors use from the parallel stages. Vehicles are not static geometry: rays pass through
// them.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace cfswarm {

// Static geometry: a box or an upright cylinder (axis along the shape's z), posed in the world.
struct StaticShape {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WS = Eigen::Quaterniond::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // box edges; cylinder: (2 r, 2 r, height)
};

// The first static surface along a segment.
struct RayHit {
  bool hit = false;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  // Outward surface normal; for a segment that starts inside a solid, minus its direction.
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();
  double distance_m = 0;  // from the segment's start
  int obstacle = -1;      // obstacle index, or -1 for the ground
};

class StaticRayCaster {
 public:
  // The ground is the top face z = 0 of a slab |x|, |y| <= kGroundHalfSize, 1 m thick (as the
  // physics has it, engine/bullet_world.cc).
  static constexpr double kGroundHalfSize = 1.0e4;

  explicit StaticRayCaster(bool ground = true);

  // Adds obstacle `obstacle`'s shapes (its index in RayHit). Queries see them after Build().
  void Add(const std::vector<StaticShape>& shapes, int obstacle);
  // Builds the hierarchy and the height grid; call once after the last Add, before any query
  // from another thread. O(n log n) in the shapes.
  void Build();

  // The first static surface along the segment from_W -> to_W (closed solids: a segment starting
  // inside one hits at its start). Thread-safe, allocation-free.
  RayHit CastRay(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const;
  // The height of p_W above the first static surface straight below it (world -z), if one is
  // within max_m: z minus the top of the highest shape whose footprint holds (x, y) and whose
  // top is not above p_W, or 0 when p_W is inside (or on) a solid; +inf when there is none
  // within max_m. What CastRay(p_W, p_W - (0, 0, max_m)) finds as distance_m, without a general
  // ray: the ground's, the boxes' and the cylinders' tops are horizontal (shapes rotated about z
  // only; any other rotation takes that shape's ray test), so it is a grid cell, footprint tests
  // and one subtraction. Thread-safe, allocation-free.
  double HeightBelow(const Eigen::Vector3d& p_W, double max_m) const {
    if (!(max_m >= 0.0)) return std::numeric_limits<double>::infinity();
    double best = std::numeric_limits<double>::infinity();
    if (ground_ && std::abs(p_W.x()) <= kGroundHalfSize && std::abs(p_W.y()) <= kGroundHalfSize) {
      best = GroundHeightBelow(p_W.z(), max_m);
    }
    return nodes_.empty() ? best : ObstacleHeightBelow(p_W, max_m, best);
  }
  // HeightBelow of a point over the ground slab at height z, with no obstacle anywhere: the
  // slab's top is z = 0 (a coordinate that is not a number fails every test here).
  static double GroundHeightBelow(double z, double max_m) {
    if (!(max_m >= 0.0) || !(z >= -1.0 && z <= max_m)) {
      return std::numeric_limits<double>::infinity();
    }
    return std::max(z, 0.0);
  }
  // True if there are no obstacles and every point within `radius` of p_W sideways is over the
  // ground slab: HeightBelow of such a point is GroundHeightBelow of its height.
  bool OnlyGroundNear(const Eigen::Vector3d& p_W, double radius) const {
    return ground_ && nodes_.empty() && std::abs(p_W.x()) + radius <= kGroundHalfSize &&
           std::abs(p_W.y()) + radius <= kGroundHalfSize;
  }
  // Whether p_W lies inside an obstacle's shape (not the ground). Thread-safe.
  bool Inside(const Eigen::Vector3d& p_W) const;
  // An upper bound of the highest static surface (ground included) over the x-y rectangle
  // [lo_W, hi_W], or -inf over nothing. Cheap (a few cells of a 2-D grid): a point higher than
  // this by more than a ray's length needs no ray cast downwards.
  double TopBound(const Eigen::Vector2d& lo_W, const Eigen::Vector2d& hi_W) const {
    double top = -std::numeric_limits<double>::infinity();
    if (ground_ && hi_W.x() >= -kGroundHalfSize && lo_W.x() <= kGroundHalfSize &&
        hi_W.y() >= -kGroundHalfSize && lo_W.y() <= kGroundHalfSize) {
      top = 0.0;
    }
    return grid_top_.empty() ? top : GridTopBound(lo_W, hi_W, top);
  }

  bool ground() const { return ground_; }
  std::size_t num_shapes() const { return prims_.size(); }
  // Bytes held by the hierarchy, the shapes and the grid.
  std::size_t memory_bytes() const;

 private:
  struct Prim {
    Eigen::Vector3d center_W;
    Eigen::Vector3d half_m;  // box half edges; cylinder (r, r, half height)
    std::int32_t rotation;   // index into rotations_ (R_WS), or -1 when axis-aligned
    std::int32_t obstacle;
    bool cylinder;
    bool flat_top;  // its local z is the world's (axis-aligned or rotated about z only)
  };
  // A node of the hierarchy: bounds rounded outwards to float; children or a range of prims.
  struct Node {
    float lo[3];
    float hi[3];
    std::int32_t first;  // leaf: first prim in order_; inner: index of the second child
    std::int32_t count;  // leaf: prims (> 0); inner: 0 (the first child is the next node)
  };
  static constexpr int kLeafSize = 4;
  static constexpr int kMaxDepth = 64;

  int BuildNode(int begin, int end, int depth);
  // Ray against one prim in the prim's frame: entry parameter in [0, t_max) and the normal.
  bool HitPrim(const Prim& prim, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
               double* t, Eigen::Vector3d* normal_W) const;
  bool InsidePrim(const Prim& prim, const Eigen::Vector3d& p_W) const;
  // HeightBelow against one prim: the height of p_W above its top if its footprint holds p_W,
  // 0 inside it, +inf when it is not below p_W.
  double PrimHeightBelow(const Prim& prim, const Eigen::Vector3d& p_W, double max_m) const;
  // TopBound's obstacles, given the ground's answer `top`.
  double GridTopBound(const Eigen::Vector2d& lo_W, const Eigen::Vector2d& hi_W, double top) const;
  // HeightBelow's obstacles, given the ground's answer `best`.
  double ObstacleHeightBelow(const Eigen::Vector3d& p_W, double max_m, double best) const;
  void BuildGrid();

  bool ground_;
  Prim ground_prim_;  // the ground slab, tested apart from the hierarchy
  bool built_ = true;
  std::vector<Prim> prims_;
  std::vector<Eigen::Matrix3d> rotations_;  // R_WS of rotated prims
  std::vector<std::int32_t> order_;         // prim indices, grouped by leaf
  std::vector<Node> nodes_;
  // Height grid over the prims' x-y bounds: per cell, an upper bound of the tops of the prims
  // whose bounds overlap the cell.
  Eigen::Vector2d grid_origin_W_ = Eigen::Vector2d::Zero();
  double grid_cell_m_ = 0.25;
  int grid_nx_ = 0;
  int grid_ny_ = 0;
  std::vector<float> grid_top_;
};

}  // namespace cfswarm
