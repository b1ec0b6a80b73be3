#include "tests/sim/dense/facing_views.h"

#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"

namespace uavrecon::dense::testing {

DefaultSceneCamera MakeDefaultSceneCamera() {
  const auto spec = spec::DefaultMissionSpec();
  DefaultSceneCamera made;
  made.scene = world::Scene::Create(spec.scene(), spec.seed()).value();
  made.renderer = camera::StereoRenderer::Create(spec.camera(), made.scene.get(), spec.seed()).value();
  return made;
}

FacingView RenderFacingAxis(const camera::StereoRenderer& renderer, const Eigen::Vector3d& position_m,
                            double pitch_rad, int index, bool with_depth) {
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.translation() = position_m;
  T_world_body.linear() = geometry::BodyRotationFromYawPitch(geometry::YawFacingAxis(position_m), pitch_rad);
  FacingView view;
  renderer.RenderStereo(T_world_body, index * 0.1, index, with_depth, &view.frame);
  view.T_world_camera = T_world_body * renderer.T_body_camera();
  return view;
}

}  // namespace uavrecon::dense::testing
