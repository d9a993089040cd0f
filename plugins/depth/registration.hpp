#pragma once
// Registration of a depth image to the colour camera of an RGB-D sensor: every valid depth pixel is
// back-projected, moved into the colour camera's frame, projected with the colour camera's distortion
// and drawn into a colour-sized depth image with a z-buffer (docs/depth.md).

#include <cstdint>
#include <string>
#include <vector>

#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::depth {

/// How each depth pixel's footprint is filled in the colour image.
enum class FillMode : std::uint8_t {
  /// Each depth pixel fills its footprint in the colour image: triangles join the projected centres
  /// of neighbouring pixels on one surface (depths within max_depth_jump_mm), depth interpolated;
  /// pixels at the edge of a surface also fill their own footprint. Dense: no grid of holes, while
  /// missing returns and occlusion shadows stay holes.
  kFootprint,
  /// Each depth pixel writes the one colour pixel its centre falls in: sparse, like a point cloud.
  kPoint,
};

struct RegistrationOptions {
  double max_depth_jump_mm = 30.0;  ///< [mm] neighbours further apart along the colour axis are not joined
  double min_depth_mm = 500.0;      ///< [mm] nearer depth readings are ignored
  double max_depth_mm = 4500.0;     ///< [mm] further depth readings are ignored
  FillMode fill = FillMode::kFootprint;
  int threads = 1;  ///< footprint filling in this many bands of colour rows, in parallel (1 ... 8)
};

/// Every depth pixel of one frame as a point of the colour camera (DepthRegistration::project): per
/// depth pixel (row-major, the depth camera's size) the point in the colour camera's optical frame
/// [mm] and where it lands in the colour image [px, pixel centres at integers]; z_mm = 0: no point
/// (no return, out of range, behind the colour camera or outside its view).
struct ProjectedDepth {
  int width = 0;   ///< the depth camera's size [px]
  int height = 0;
  std::vector<float> x_mm, y_mm, z_mm;  ///< p_C [mm]
  std::vector<float> u_px, v_px;        ///< the colour pixel p_C projects to, with the colour distortion
};

/// The cameras' problem in words ("info.depth.fx is 0: must be > 0"), or empty when usable.
std::string check_cameras(const RgbdCameraInfo& info);
/// The depth image's problem against info.depth, or empty when usable.
std::string check_depth_image(const Image& depth, const CameraInfo& depth_camera);

/// Registers depth images of one RGB-D sensor. Holds the per-depth-pixel table of undistorted rays
/// (rebuilt only when the cameras change) and the per-frame scratch buffers. One call at a time.
class DepthRegistration {
 public:
  /// Uses these cameras from now on; rebuilds the ray table only when they differ from the current
  /// ones. Throws std::invalid_argument with check_cameras()'s message on unusable cameras.
  void set_cameras(const RgbdCameraInfo& info);
  /// How many times the ray table has been built (for tests of the cache).
  [[nodiscard]] std::uint64_t table_builds() const { return table_builds_; }
  [[nodiscard]] bool has_cameras() const { return has_cameras_; }

  /// Registers `depth` (gray16, counts of info.depth_unit_m, the size of info.depth; checked with
  /// check_depth_image() by the caller) into `out`: gray16, the colour camera's size, zero-filled by
  /// the caller; written: depth along the colour camera's optical axis [mm], 0 = unknown.
  void register_depth(const Image& depth, const RegistrationOptions& options, Image& out);

  /// The first step of register_depth() alone: every depth pixel of `depth` (checked by the caller)
  /// back-projected, moved into the colour camera's frame and projected into the colour image, without
  /// drawing anything (`options.fill` and `threads` are not used). For samplers that work on points.
  /// Only the depth pixels x0 <= x < x1, y0 <= y < y1 are written (clamped to the image; the rest of
  /// `out` is left as it was): a sampler projects the part of the image its boxes can reach.
  void project(const Image& depth, const RegistrationOptions& options, ProjectedDepth& out, int x0 = 0, int y0 = 0,
               int x1 = 1 << 30, int y1 = 1 << 30) const;

  /// The depth camera's centre in the colour camera's frame [mm] (the origin of every depth ray).
  void depth_origin_mm(float& x, float& y, float& z) const {
    x = t_mm_[0];
    y = t_mm_[1];
    z = t_mm_[2];
  }

 private:
  void build_table();

  RgbdCameraInfo info_;
  bool has_cameras_ = false;
  std::uint64_t table_builds_ = 0;

  // Per depth pixel (row-major, depth size): the undistorted ray (x/z, y/z), NaN where the distortion
  // model could not be inverted; the ray's change per pixel step (x, y), for footprints.
  std::vector<float> ray_x_, ray_y_, step_x_, step_y_;
  std::vector<std::uint8_t> ray_ok_;
  // Colour camera and transform as floats for the per-pixel loop.
  float R_[9]{}, t_mm_[3]{};
  float r2_max_ = 0.0F;  ///< colour: undistorted squared radius beyond which points are dropped

  // Per frame, per depth pixel: colour pixel coordinates and depth along the colour axis [mm]
  // (0: no point).
  std::vector<float> u_, v_, z_;
  std::vector<std::uint8_t> blocks_;          ///< per 2x2 block at its top-left pixel: triangles drawn (bits 0, 1)
  std::vector<float> row_v_min_, row_v_max_;  ///< per depth row: the colour rows its footprints can reach
};

}  // namespace pipekit::depth
