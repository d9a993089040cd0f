#include "depth_to_color.hpp"

#include <sstream>
#include <stdexcept>

namespace pipekit::depth {

void DepthToColor::configure(Config& cfg) {
  const auto p = cfg.params<Params>();
  if (p.max_depth_mm <= p.min_depth_mm) {
    std::ostringstream os;
    os << "max_depth_mm must be greater than min_depth_mm (" << p.min_depth_mm << ")";
    cfg.fail("max_depth_mm", os.str());
  }
  if (p.max_depth_mm > 65535.0) cfg.fail("max_depth_mm", "max_depth_mm must be at most 65535 (16-bit millimetres)");
  options_.max_depth_jump_mm = p.max_depth_jump_mm;
  options_.min_depth_mm = p.min_depth_mm;
  options_.max_depth_mm = p.max_depth_mm;
  options_.threads = static_cast<int>(p.threads);
  options_.fill = p.fill == "point" ? FillMode::kPoint : FillMode::kFootprint;
}

Status DepthToColor::process(Context& ctx) {
  const Image& depth = ctx.get(kDepth);
  const RgbdCameraInfo& info = ctx.get(kInfo);
  if (std::string e = check_cameras(info); !e.empty()) return Status::error(e);
  if (std::string e = check_depth_image(depth, info.depth); !e.empty()) return Status::error(e);
  registration_.set_cameras(info);
  Image out = Image::allocate(info.color.width, info.color.height, PixelFormat::kGray16, "color");
  registration_.register_depth(depth, options_, out);
  ctx.emit(kRegistered, std::move(out));
  return Status::ok();
}

}  // namespace pipekit::depth
