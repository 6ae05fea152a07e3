#pragma once
// Off-screen OpenGL rendering with OSMesa (software, llvmpipe): needs no
// display and no GPU. Fixed-function GL: directional light with ambient,
// Gouraud shading, planar projected shadows on the ground, a ground grid,
// supersampling anti-aliasing; output RGB8 rows top to bottom.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "robot3d/render/camera.h"
#include "robot3d/render/image.h"
#include "robot3d/render/scene.h"

namespace robot3d::render {

struct RenderOptions {
  /// Supersampling factor: the scene is drawn at (factor * width) x (factor * height) and
  /// area-averaged down (1: no anti-aliasing; 1..4, fractions allowed, e.g. 1.5 averages 2.25
  /// samples per pixel; lowered when the drawing buffer would exceed OSMesa's maximum size).
  /// Rendering time grows with factor^2 (llvmpipe is fill-rate bound).
  double supersample = 2;
  ColourMode colour_mode = ColourMode::kByModuleType;
  bool shadows = true;
  /// Direction from the scene towards the (directional) light; need not be unit length.
  Eigen::Vector3d light_direction{0.35, -0.45, 1.0};
  float ambient = 0.35f;  ///< ambient light intensity, 0..1
  float diffuse = 0.75f;  ///< diffuse light intensity, 0..1
  float shadow_opacity = 0.45f;
  double near_m = 0.02;  ///< near clipping distance, m
  double far_m = 400;    ///< far clipping distance, m (the ground extends to 0.9 of it)
};

/// Renders scenes into images. Owns one OSMesa context; use it from one thread at a time.
class Renderer {
 public:
  /// Creates the OSMesa context; throws robot3d::Error when OSMesa cannot.
  explicit Renderer(const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `scene` seen from `view` into a size.width x size.height RGB8 image.
  Image Render(const Scene& scene, const CameraView& view, ImageSize size);

  /// Like Render, into `image` (resized when needed), reusing its memory.
  void RenderInto(const Scene& scene, const CameraView& view, ImageSize size, Image& image);

  /// Draws `scene` for a frame of `size` into `frame` at the drawing size (DrawingSize),
  /// without averaging it down (frame.rgba resized when needed, its memory reused).
  void RenderRgba(const Scene& scene, const CameraView& view, ImageSize size, RgbaFrame& frame);

  /// The size a frame of `size` is drawn at: `size` times the supersampling factor, lowered to
  /// fit OSMesa's largest buffer.
  ImageSize DrawingSize(ImageSize size) const;

  const RenderOptions& options() const { return options_; }
  RenderOptions& mutable_options() { return options_; }

  /// The largest drawing buffer side OSMesa accepts here, pixels.
  int max_buffer_side() const;

  /// GL_RENDERER of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string gl_renderer() const;

 private:
  struct Context;
  // draws into `rgba` (drawing.width x drawing.height RGBA8, resized when needed)
  void Draw(const Scene& scene, const CameraView& view, ImageSize size, ImageSize drawing,
            std::vector<std::uint8_t>& rgba);
  RenderOptions options_;
  std::unique_ptr<Context> context_;
};

}  // namespace robot3d::render
