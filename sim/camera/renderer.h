// Ray-cast rendering of the scene into rectified stereo images (Embree 3).
//
// Shading is Lambertian with one directional light plus ambient; textures are sampled with
// trilinear mip-mapping sized to each pixel's footprint on the surface. Rays are traced in
// coherent 4x4 packets (rtcIntersect16); packets whose rays all miss the object's bounds skip
// Embree, since the ground (z = 0) and the sky are analytic. Silhouette pixels (where the
// surface class changes between neighbours) are re-sampled `edge_samples_per_pixel` times for
// anti-aliasing. Optional Gaussian noise is seeded per frame, so images are byte-identical for
// a spec, seed and frame index.
#ifndef UAVRECON_SIM_CAMERA_RENDERER_H_
#define UAVRECON_SIM_CAMERA_RENDERER_H_

#include <cstdint>
#include <memory>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "absl/status/statusor.h"
#include "sim/camera/stereo_camera.h"
#include "sim/world/scene.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::camera {

enum class SurfaceClass : uint8_t { kSky = 0, kGround = 1, kObject = 2 };

struct RenderedView {
  cv::Mat image;          // CV_8UC1 grey levels
  cv::Mat depth_m;        // CV_32FC1 z-depth in the optical frame; +inf for sky (if requested)
  cv::Mat surface_class;  // CV_8UC1 SurfaceClass per pixel (always filled)
};

// What SLAM receives: the rectified pair and its timestamp; the depth is ground truth for
// tests and is left empty unless requested.
struct StereoFrame {
  double timestamp_s = 0;
  int64_t frame_index = 0;
  cv::Mat left;
  cv::Mat right;
  cv::Mat left_depth_m;
};

class StereoRenderer {
 public:
  // `scene` must outlive the renderer. INVALID_ARGUMENT for camera settings that cannot render
  // (zero size, non-positive FOV or baseline). `seed` drives the image noise.
  static absl::StatusOr<std::unique_ptr<StereoRenderer>> Create(
      const uavrecon::v1::CameraSpec& spec, const world::Scene* scene, uint64_t seed);

  const StereoIntrinsics& intrinsics() const { return intrinsics_; }
  // Left camera optical frame in the vehicle body frame.
  const Eigen::Isometry3d& T_body_camera() const { return T_body_camera_; }

  // Renders one image from a camera whose optical frame sits at `T_world_camera`. `noise_key`
  // selects the noise pattern (any value; the same key gives the same noise). Reuses the
  // buffers in `view`. Not thread-safe for one `view`; the renderer itself is const.
  void RenderView(const Eigen::Isometry3d& T_world_camera, bool with_depth, uint64_t noise_key,
                  RenderedView* view) const;

  // Renders the stereo pair for the vehicle at `T_world_body`.
  void RenderStereo(const Eigen::Isometry3d& T_world_body, double timestamp_s, int64_t frame_index,
                    bool with_depth, StereoFrame* frame) const;

 private:
  StereoRenderer(const uavrecon::v1::CameraSpec& spec, const world::Scene* scene, uint64_t seed);

  // Colour of one ray; sets class and z-depth (ray direction has optical z = 1).
  float ShadeRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float object_t,
                 uint32_t prim_id, float bary_u, float bary_v, SurfaceClass* surface,
                 float* depth) const;
  // Pixel rectangle [x0, x1) x [y0, y1) that can contain the object for this camera pose;
  // the whole image when a bound corner lies behind the camera.
  void ObjectPixelRect(const Eigen::Isometry3d& T_world_camera, int* x0, int* y0, int* x1, int* y1) const;
  // Traces a single ray through the object (for anti-aliasing samples).
  float TraceAndShade(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      SurfaceClass* surface) const;

  uavrecon::v1::CameraSpec spec_;
  const world::Scene* scene_;
  uint64_t seed_;
  StereoIntrinsics intrinsics_;
  Eigen::Isometry3d T_body_camera_;
  Eigen::AlignedBox3d object_bounds_;
  float ground_mean_albedo_ = 0.5f;
  Eigen::Vector3f light_direction_;
};

}  // namespace uavrecon::camera

#endif  // UAVRECON_SIM_CAMERA_RENDERER_H_
