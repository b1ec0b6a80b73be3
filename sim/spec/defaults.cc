#include "sim/spec/defaults.h"

namespace uavrecon::spec {
namespace {

using uavrecon::v1::MissionSpec;

void SetVector(uavrecon::v1::Vector3* v, double x, double y, double z) {
  v->set_x(x);
  v->set_y(y);
  v->set_z(z);
}

void FillScene(uavrecon::v1::SceneSpec* scene) {
  auto* object = scene->mutable_object();
  // Thesis Table 5.3: a cylinder of 2 m diameter and 4.5 m height centred at the origin.
  object->set_shape(uavrecon::v1::CYLINDER);
  object->mutable_cylinder()->set_radius_m(1.0);
  object->mutable_cylinder()->set_height_m(4.5);
  // Ours: a cuboid with the cylinder's footprint width and height (thesis 5.1.2 failure case).
  object->mutable_cuboid()->set_size_x_m(2.0);
  object->mutable_cuboid()->set_size_y_m(2.0);
  object->mutable_cuboid()->set_height_m(4.5);
  object->mutable_cuboid()->set_yaw_deg(0.0);
  // Ours: a dome of the same overall height: 3.5 m wall plus a 1 m hemispherical cap.
  object->mutable_dome()->set_radius_m(1.0);
  object->mutable_dome()->set_wall_height_m(3.5);
  // Meshes: metres, placed at the origin, resting on the ground.
  object->mutable_mesh()->set_scale(1.0);
  SetVector(object->mutable_mesh()->mutable_position_m(), 0.0, 0.0, 0.0);
  object->mutable_mesh()->set_rest_on_ground(true);

  // Thesis 5.1.1: "old scratched metal" was the texture used for all experiments.
  scene->mutable_texture()->set_kind(uavrecon::v1::SCRATCHED_METAL);
  // Ours: one tile per metre of surface, so the 6.3 m circumference shows ~6 tiles.
  scene->mutable_texture()->set_tile_size_m(1.0);

  // Ours: a gravel ground patch (Gazebo's default world has a ground plane too).
  scene->mutable_ground()->set_enabled(true);
  scene->mutable_ground()->mutable_texture()->set_kind(uavrecon::v1::GRAVEL);
  scene->mutable_ground()->mutable_texture()->set_tile_size_m(2.0);
  scene->mutable_ground()->set_size_m(40.0);

  // Ours: a sun high in the sky, off-axis so the cylinder shows shading.
  scene->mutable_light()->set_azimuth_deg(30.0);
  scene->mutable_light()->set_elevation_deg(50.0);
  scene->mutable_light()->set_ambient(0.35);
  scene->mutable_light()->set_sky_brightness(0.8);
}

void FillVehicle(uavrecon::v1::VehicleSpec* vehicle) {
  // Issue 4 / notes: a fully-actuated hexarotor of about 2 kg with 0.25 m arms and rotors
  // tilted +-30 deg about their arms (hover efficiency cos 30 = 0.87).
  vehicle->set_mass_kg(2.0);
  // Ours: a 2 kg frame with 0.25 m arms (six 60 g motors at the hubs plus the core).
  SetVector(vehicle->mutable_inertia_kg_m2(), 0.03, 0.03, 0.05);
  vehicle->set_arm_length_m(0.25);
  vehicle->set_rotor_tilt_deg(30.0);
  // Ours: thrust-to-weight about 2.6 at 30 deg tilt (hover needs 3.8 N per rotor).
  vehicle->set_max_rotor_thrust_n(10.0);
  // Issue 4: first-order rotor lag of about 30 ms (RotorS firefly: 12.5 ms up, 25 ms down).
  vehicle->set_rotor_time_constant_s(0.03);
  // Typical propeller torque-to-thrust ratio (RotorS moment constant 0.016 m).
  vehicle->set_rotor_drag_torque_m(0.016);
  vehicle->set_linear_drag_n_s_m(0.25);
  vehicle->set_angular_drag_n_m_s_rad(0.01);
  // Ours: arm plus propeller radius (0.25 + 0.12) rounded up.
  vehicle->set_collision_radius_m(0.4);
  // Ours: take off from the ground on the polar cylinder (radius 4 m), facing the axis.
  auto* start = vehicle->mutable_start_pose();
  SetVector(start->mutable_position_m(), 4.0, 0.0, 0.0);
  start->set_yaw_deg(180.0);
  start->set_pitch_deg(0.0);
  // Issue 4: fixed physics step at 500 Hz.
  vehicle->set_physics_rate_hz(500.0);
  // Thesis experiments have no wind.
  SetVector(vehicle->mutable_wind()->mutable_constant_velocity_m_s(), 0.0, 0.0, 0.0);
  vehicle->mutable_wind()->set_gust_stddev_m_s(0.0);
  vehicle->mutable_wind()->set_gust_time_constant_s(2.0);
}

void FillCamera(uavrecon::v1::CameraSpec* camera) {
  // Issue 2: 640x480 at 10 Hz.
  camera->set_width_px(640);
  camera->set_height_px(480);
  // Ours: 80 deg horizontal FOV (the RotorS VI-Sensor camera's 1.396 rad).
  camera->set_horizontal_fov_deg(80.0);
  // VI-Sensor stereo baseline of 0.11 m.
  camera->set_baseline_m(0.11);
  camera->set_frame_rate_hz(10.0);
  // Ours: camera 10 cm ahead of the centre of mass, 5 cm below, looking along body +x.
  SetVector(camera->mutable_mount_offset_m(), 0.1, 0.0, -0.05);
  camera->set_mount_pitch_deg(0.0);
  // Gazebo cameras are noiseless unless configured.
  camera->set_noise_stddev_levels(0.0);
  camera->set_edge_samples_per_pixel(4);
}

void FillSlam(uavrecon::v1::SlamSpec* slam) {
  // Issue 2 / ORB-SLAM2: 1000 features, 8 levels at scale 1.2, FAST 20 falling back to 7
  // (ORB-SLAM2's shipped EuRoC settings).
  slam->set_num_features(1000);
  slam->set_pyramid_levels(8);
  slam->set_pyramid_scale_factor(1.2);
  slam->set_fast_threshold_initial(20);
  slam->set_fast_threshold_min(7);
  // ORB-SLAM2 section III-A: a stereo point is close when depth < 40 baselines.
  slam->set_max_depth_baselines(40.0);
  slam->set_mapping_thread(false);
}

void FillDense(uavrecon::v1::DenseSpec* dense) {
  // Issue 17, measured in docs/dense.md: StereoBM with 11 px blocks and a 5 px silhouette
  // margin, depth within ORB-SLAM2's close range (40 baselines of 0.11 m), 2 cm voxels with
  // 8 cm truncation (4 voxels); fusing again from the final poses changed nothing measurable.
  dense->set_enabled(true);
  dense->set_voxel_size_m(0.02);
  dense->set_truncation_m(0.08);
  dense->set_min_depth_m(0.5);
  dense->set_max_depth_m(4.4);
  dense->set_block_size_px(11);
  dense->set_num_disparities(64);
  dense->set_edge_margin_px(5);
  dense->set_left_right_check(false);
  dense->set_refuse_at_end(false);
  // Extracting and scoring ~100k points takes ~0.3-0.5 s (docs/dense.md): every 30 s of
  // flight is about 1% of a mission's wall time.
  dense->set_metrics_period_s(30.0);
}

void FillPlanner(uavrecon::v1::PlannerSpec* planner) {
  // Thesis Table 5.3: the proposed method.
  planner->set_strategy(uavrecon::v1::DENSITY_NBV);
  // Table 5.3: polar coordinate system of 8 m diameter.
  planner->set_polar_radius_m(4.0);
  // Tables 5.1 and 5.3: 0.2 rad/s and 0.2 m/s.
  planner->set_angular_velocity_rad_s(0.2);
  planner->set_vertical_velocity_m_s(0.2);
  // Thesis 3.2: "a negligible amount of vertical lift" before the helix; ours 0.5 m.
  planner->set_initial_height_m(0.5);
  // Tables 5.1 and 5.3: helices over the 4.5 m height of the object.
  planner->set_helix_height_m(4.5);
  // Table 5.3: one rotation; Table 5.1: 10 rotations; Table 5.11: 36 rotations up and down.
  planner->set_initial_helix_rotations(1.0);
  planner->set_baseline_helix_rotations(10.0);
  planner->set_double_helix_rotations_per_leg(18.0);
  // Table 5.1: pitch 0 during helices.
  planner->set_helix_pitch_deg(0.0);
  // Table 5.3: 0.4 m voxels, fewer than 5 points per voxel.
  planner->set_voxel_resolution_m(0.4);
  planner->set_nop_threshold(5);
  // Thesis 4.2 and Table 5.6 case 9: NBVs raised 0.5 m and pitched 10 deg.
  planner->set_nbv_z_offset_m(0.5);
  planner->set_nbv_pitch_deg(10.0);
  // Ours: the thesis estimates the normal "from neighbouring points" without a count.
  planner->set_normal_neighbours(20);
  // Thesis 3.3 crop box; margins ours: 0.5 m inside the polar cylinder, 5 cm above ground.
  planner->mutable_crop_box()->set_radial_margin_m(0.5);
  planner->mutable_crop_box()->set_min_z_m(0.05);
  planner->mutable_crop_box()->set_max_z_m(20.0);
  // Thesis 3.5 holds each NBV for a "predefined" time it does not state; ours 2 s.
  planner->set_dwell_time_s(2.0);
  planner->set_update_period_s(1.0);
  // The thesis plans on SLAM's map; the dense model's cloud costs an extraction (~0.1 s for
  // 100k points, bench/dense_bench.cc) each time the planner is given it.
  planner->set_map_source(uavrecon::v1::SPARSE);
  planner->set_dense_map_period_s(5.0);
  // Issue 18: the NBV strategies' first flight needs no object size (the thesis's helix
  // assumes the 4.5 m cylinder); the thesis reproductions ask for THESIS_HELIX. The margin is
  // the NBVs' own height offset (nbv_z_offset_m, thesis 4.2).
  planner->set_first_flight(uavrecon::v1::SIZE_FREE);
  planner->set_first_flight_top_margin_m(0.5);
  // Thesis 3.7 / overall algorithm: F_THRESHOLD of 500 points; the window is ours.
  planner->mutable_termination()->set_points_growth_threshold(500);
  planner->mutable_termination()->set_growth_window_s(60.0);
  // Thesis Table 5.7 ran up to 1520 s; ours stops inspection at 1500 s.
  planner->mutable_termination()->set_max_mission_time_s(1500.0);
  // NBV+ (ours, thesis 6.2).
  auto* plus = planner->mutable_nbv_plus();
  plus->set_max_visits_per_voxel(2);
  plus->set_stop_when_no_nbvs(true);
  plus->set_optimise_order(true);
  plus->set_adapt_geometry(true);
  // Thesis 5.1.3: fly about 2-3 m from the surface; Table 5.3 flies 3 m from it.
  plus->set_standoff_m(3.0);
  plus->set_cover_top(true);
  // Within the default vehicle's hover pitch range (-14 .. +26 deg at 30 deg rotor tilt, docs/vehicle.md).
  plus->set_top_pitch_deg(25.0);
  // Ours (NBV+ (f)): a wall voxel of the default map holds about 100 points and its
  // neighbourhood about 900; the outlier clusters seen after a helix (stereo mismatches on
  // the horizon, cloud ends of noisy triangulation) hold 1-12 (docs/planner.md).
  plus->set_min_support_points(30);
  // Inside the default camera's close range of 40 baselines = 4.4 m (docs/slam.md): a seed-1
  // mission lost track between top views 4.05 m and 4.4 m from their voxels (docs/planner.md).
  plus->set_top_view_max_distance_m(4.0);
  // COVERAGE_NBV (ours, issue 19; docs/planner.md gives each choice's reason).
  auto* coverage = planner->mutable_coverage();
  // 10 cm voxels: 3,100 surface voxels on the reference cylinder; 80 x 60 rays per keyframe.
  coverage->set_occupancy_resolution_m(0.1);
  coverage->set_ray_pixel_step(8);
  // Inside the dense model's 4.4 m depth range, where a pixel of disparity is 0.37 m at 4 m.
  coverage->set_max_view_distance_m(4.0);
  coverage->set_max_incidence_deg(70.0);
  coverage->set_bearing_step_deg(20.0);
  coverage->set_height_step_m(0.5);
  // Within the default vehicle's hover pitch range (-14 .. +26 deg, docs/vehicle.md).
  for (const double pitch_deg : {-10.0, 0.0, 12.0, 25.0}) coverage->add_pitches_deg(pitch_deg);
  coverage->set_views_from_above(true);
  coverage->set_above_top_m(1.0);
  coverage->set_ring_offset_m(0.75);
  coverage->set_ring_pitch_deg(25.0);
  coverage->set_max_views_per_tour(6);
  // 10 voxels = 0.1 m^2 of unseen surface. A hole whose front space no ray crossed shows only
  // its rim as frontier: at 30, a 1 m^2 gap at the bottom of the reference cylinder (seed 2,
  // rim gain 18) ended the mission at dense recall 0.983; at 10 it was flown to, 1.000.
  coverage->set_min_gain_voxels(10);
  coverage->set_cost_offset_s(10.0);
  coverage->set_max_views_per_voxel(2);
  coverage->set_standoff_m(3.0);
  // Between the frame where a seed-1 dome mission lost track (climbing above the top pitched up:
  // 12% of its image with close stereo points) and what the reference cylinder's views hold
  // after the first flight (median 0.44 on the ring, 0.38 on the wall; bench/coverage_bench).
  coverage->set_min_close_view_share(0.25);
  // KNOWN_MODEL_COVERAGE (the baseline of issue 24): the 99% of the surface; 5 samples
  // at 400 per m^2 are 125 cm^2, a gain below which a view only adds stereo noise's worth.
  auto* known_model = planner->mutable_known_model();
  known_model->set_target_coverage(0.99);
  known_model->set_min_gain_samples(5);
  known_model->set_max_views(200);
  // Issue 24 compares strategies by their time to 95% dense recall.
  known_model->set_first_tour_coverage(0.95);
  // Block matching needs a window's disparity constant along the row, not across it: every
  // reference first flight fused the cylinder's top seen 82-85 deg off its normal across the
  // rows (from 0.4 m above it, 3-5 m away: dense recall 0.87 -> 0.97 in that view,
  // docs/planner.md). 85 deg, not 90: nothing seen edge-on is counted.
  known_model->set_max_slant_across_rows_deg(85.0);
  // EXTERNAL (issue 21): a planner process gets a minute to start (Debian's python3 imports
  // the package, grpc and numpy in 0.2 s here; a loaded machine or a big planner takes more)
  // and 30 s per answer. The reference helix's sparse map peaks at 16249 points (211 kB per
  // observation, docs/experiments.md), below the cap. The standoff is the vehicle's default
  // collision radius (0.4 m) with 0.6 m to spare (ours); the envelope holds the reference
  // scene's crop box and the polar cylinder with room.
  auto* external = planner->mutable_external();
  external->set_connect_timeout_s(60.0);
  external->set_answer_timeout_s(30.0);
  external->set_max_map_points(20000);
  external->set_min_standoff_m(1.0);
  external->set_min_z_m(0.3);
  external->set_max_z_m(10.0);
  external->set_max_horizontal_distance_m(10.0);
  external->set_max_views_per_answer(100);
  external->set_max_dwell_s(30.0);
  // At the reference helix's top (seed 1, tick 41) 26 unconfirmed points (one keyframe each)
  // sat 0.5-1.2 m from the vehicle, 2 m outside the object, and refused every view; of the
  // object's 4720 points then, 4649 were seen by 2 or more keyframes.
  external->set_min_observations(2);
}

void FillEval(uavrecon::v1::EvalSpec* eval) {
  // docs/architecture.md, "Metrics": recall@0.10 m, precision@0.05 m, 400 samples/m^2.
  eval->set_recall_threshold_m(0.10);
  eval->set_precision_threshold_m(0.05);
  eval->set_ground_truth_density_per_m2(400.0);
  // Thesis 2.4 does not state d_max; ours 0.10 m, the recall threshold.
  eval->set_icp_max_correspondence_m(0.10);
  eval->set_metrics_period_s(1.0);
}

void FillLimits(uavrecon::v1::LimitsSpec* limits) {
  // Ours: above the thesis's longest run (Table 5.7, 1520 s) with room for the return.
  limits->set_max_sim_time_s(1800.0);
  limits->set_max_wall_time_s(3600.0);
  limits->set_max_slam_lost_s(5.0);
}

}  // namespace

MissionSpec DefaultMissionSpec() {
  MissionSpec spec;
  spec.set_display_name("reference mission");
  spec.set_seed(1);
  FillScene(spec.mutable_scene());
  FillVehicle(spec.mutable_vehicle());
  FillCamera(spec.mutable_camera());
  FillSlam(spec.mutable_slam());
  FillDense(spec.mutable_dense());
  FillPlanner(spec.mutable_planner());
  FillEval(spec.mutable_eval());
  FillLimits(spec.mutable_limits());
  return spec;
}

}  // namespace uavrecon::spec
