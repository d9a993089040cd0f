#pragma once
// The simulated Kinect v2's camera file (configs/cameras/*.yaml): both cameras' intrinsics, where the
// depth camera sits relative to the colour camera (X_CD), where the colour camera sits in the robot
// base (X_BC), the depth noise model, the colour model and the background beyond the table.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "pipekit/sim/world.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/geometry.hpp"

namespace pipekit::sim {

/// A problem in a camera file. what() is "FILE:LINE:COL: message" (or "FILE: message" when the
/// problem is the file as a whole).
class CameraConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Time-of-flight depth errors. Every term is documented, with its source, in docs/sim-camera.md.
struct DepthNoiseModel {
  // Axial noise (Fankhauser et al., ICAR 2015):
  //   sigma_z [mm] = a0 + a1 z + a2 z^2 + angle_mm * z^1.5 * theta^2 / (pi/2 - theta)^2, z [m], theta [rad]
  double axial_a0_mm = 1.5;
  double axial_a1_mm_per_m = -0.5;
  double axial_a2_mm_per_m2 = 0.3;
  double axial_angle_mm = 0.1;
  double lateral_sigma_px = 0.8;           ///< std of the pixel a return is measured at
  double flying_edge_mm = 40.0;            ///< depth jump in a 3x3 window that makes an edge pixel
  double flying_probability = 0.5;         ///< chance that an edge pixel reports a mixed depth
  double grazing_start_deg = 70.0;         ///< incidence angle where returns start to drop out
  double grazing_end_deg = 85.0;           ///< ... and beyond which none return
  double min_signal = 0.08;                ///< ir_reflectivity * cos(theta) / z^2 [1/m^2] below which returns vanish
  double specular_saturation_cos = 0.985;  ///< cos(theta) above which a specular part saturates
  double bias_mm = 3.0;                    ///< systematic range offset at every distance [mm]
  double bias_mm_per_m = 1.0;              ///< ... plus this much per metre of depth
  double multipath_max_mm = 40.0;          ///< range error of a point enclosed by its object's surfaces at 0 m
  double multipath_range_m = 0.1;          ///< surfaces farther than this from the point add nothing
  double min_range_m = 0.5;
  double max_range_m = 4.5;
};

struct ColorModel {
  Vec3 light_direction_B{0.3, 0.2, 1.0};  ///< towards the (distant) light, robot base frame
  double ambient = 0.35;
  double diffuse = 0.65;
  double specular_exponent = 40.0;
  double specular_strength = 0.8;  ///< highlight of a part with specularity 1 [fraction of 255]
  double noise_sigma = 2.0;        ///< sensor noise per channel [8-bit counts]
  double blur_sigma_px = 0.0;      ///< optical blur [px], 0 = none
};

/// What lies beyond the table: a floor and the wall behind the robot.
struct Background {
  double floor_below_table_m = 0.75;  ///< the floor is this far below the table top
  double wall_x_m = -0.8;             ///< a wall at x = wall_x_m in the base, facing +x
  Rgb floor{110, 105, 100};
  Rgb wall{205, 200, 190};
  double ir_reflectivity = 0.6;
};

struct KinectConfig {
  std::string file;     ///< where it was read from (for messages)
  RgbdCameraInfo info;  ///< colour camera, depth camera, X_CD, depth unit
  Pose X_BC;            ///< the colour camera in the robot base
  DepthNoiseModel depth_noise;
  ColorModel color;
  Background background;
};

/// Reads and checks a camera file. Throws CameraConfigError naming the file, line and column.
KinectConfig load_kinect_config(const std::filesystem::path& file);
/// The same from YAML text; `name` stands for the file in messages.
KinectConfig parse_kinect_config(const std::string& yaml_text, const std::string& name);

}  // namespace pipekit::sim
