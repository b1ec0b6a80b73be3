#include "sim/occupancy/frontier.h"

namespace uavrecon::occupancy {
namespace {

bool HasOccupiedNeighbour(const OccupancyGrid& grid, const Eigen::Vector3i& index) {
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (grid.At(index + Eigen::Vector3i(dx, dy, dz)) == VoxelState::kOccupied) return true;
      }
    }
  }
  return false;
}

}  // namespace

std::vector<FrontierVoxel> FindSurfaceFrontier(const OccupancyGrid& grid, const FrontierRegion& region) {
  static const Eigen::Vector3i kFaces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                            {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<FrontierVoxel> frontier;
  const Eigen::Vector3i& size = grid.size();
  for (int k = 0; k < size.z(); ++k) {
    for (int j = 0; j < size.y(); ++j) {
      for (int i = 0; i < size.x(); ++i) {
        const Eigen::Vector3i index(i, j, k);
        if (grid.At(index) != VoxelState::kUnknown) continue;
        const Eigen::Vector3d centre = grid.Centre_m(index);
        if (centre.z() < region.min_z_m || centre.z() > region.max_z_m ||
            centre.head<2>().norm() > region.radius_m) {
          continue;
        }
        Eigen::Vector3d towards_free = Eigen::Vector3d::Zero();
        int free_faces = 0;
        for (const Eigen::Vector3i& face : kFaces) {
          if (grid.At(index + face) != VoxelState::kFree) continue;
          towards_free += face.cast<double>();
          ++free_faces;
        }
        if (free_faces == 0) continue;
        if (!HasOccupiedNeighbour(grid, index)) continue;
        FrontierVoxel voxel;
        voxel.index = index;
        voxel.centre_m = centre;
        // Free on opposite faces cancels out: such a voxel is seen from either side; up is as
        // good a guess as any.
        voxel.free_direction = towards_free.squaredNorm() > 0 ? towards_free.normalized() : Eigen::Vector3d::UnitZ();
        frontier.push_back(voxel);
      }
    }
  }
  return frontier;
}

}  // namespace uavrecon::occupancy
