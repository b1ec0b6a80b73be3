// Rendered stereo views of the default scene (the reference cylinder) from poses facing its
// axis: the inputs of the dense-model tests.
#ifndef UAVRECON_TESTS_SIM_DENSE_FACING_VIEWS_H_
#define UAVRECON_TESTS_SIM_DENSE_FACING_VIEWS_H_

#include <memory>

#include <Eigen/Geometry>

#include "sim/camera/renderer.h"
#include "sim/world/scene.h"

namespace uavrecon::dense::testing {

struct DefaultSceneCamera {
  std::unique_ptr<world::Scene> scene;
  std::unique_ptr<camera::StereoRenderer> renderer;  // uses *scene
};
// The default spec's scene and camera (aborts the test binary if they cannot be built).
DefaultSceneCamera MakeDefaultSceneCamera();

struct FacingView {
  camera::StereoFrame frame;  // its own images (and the true left depth if asked for)
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  // the left camera, true
};
// The pair seen from `position_m`, facing the world z axis, pitched `pitch_rad` down.
FacingView RenderFacingAxis(const camera::StereoRenderer& renderer, const Eigen::Vector3d& position_m,
                            double pitch_rad, int index, bool with_depth);

}  // namespace uavrecon::dense::testing

#endif  // UAVRECON_TESTS_SIM_DENSE_FACING_VIEWS_H_
