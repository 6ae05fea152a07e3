#include "robot3d/render/renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "robot3d/common/error.h"

namespace robot3d::render {
namespace {

// triangles of unit shapes, per corner: normal (3) then position (3), CCW seen from outside
using VertexData = std::vector<float>;

void AddCorner(VertexData& data, const Eigen::Vector3f& n, const Eigen::Vector3f& p) {
  data.insert(data.end(), {n.x(), n.y(), n.z(), p.x(), p.y(), p.z()});
}

// the cube [-1, 1]^3
VertexData MakeUnitBox() {
  VertexData data;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      Eigen::Vector3f u = Eigen::Vector3f::Zero();
      Eigen::Vector3f v = Eigen::Vector3f::Zero();
      u[(axis + 1) % 3] = 1;
      v[(axis + 2) % 3] = 1;
      if (sign < 0) std::swap(u, v);
      const Eigen::Vector3f c[4] = {n - u - v, n + u - v, n + u + v, n - u + v};
      for (int i : {0, 1, 2, 0, 2, 3}) AddCorner(data, n, c[i]);
    }
  }
  return data;
}

// the cylinder of radius 1 along z from -0.5 to 0.5, with caps
VertexData MakeUnitCylinder(int segments) {
  VertexData data;
  const Eigen::Vector3f up(0, 0, 1);
  for (int i = 0; i < segments; ++i) {
    const float a0 = 2 * std::numbers::pi_v<float> * i / segments;
    const float a1 = 2 * std::numbers::pi_v<float> * (i + 1) / segments;
    const Eigen::Vector3f n0(std::cos(a0), std::sin(a0), 0);
    const Eigen::Vector3f n1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f b0 = n0 - 0.5f * up, t0 = n0 + 0.5f * up;
    const Eigen::Vector3f b1 = n1 - 0.5f * up, t1 = n1 + 0.5f * up;
    AddCorner(data, n0, b0);
    AddCorner(data, n1, b1);
    AddCorner(data, n1, t1);
    AddCorner(data, n0, b0);
    AddCorner(data, n1, t1);
    AddCorner(data, n0, t0);
    AddCorner(data, up, 0.5f * up);
    AddCorner(data, up, t0);
    AddCorner(data, up, t1);
    AddCorner(data, -up, -0.5f * up);
    AddCorner(data, -up, b1);
    AddCorner(data, -up, b0);
  }
  return data;
}

// the sphere of radius 1
VertexData MakeUnitSphere(int slices, int stacks) {
  VertexData data;
  auto point = [&](int slice, int stack) {
    const float theta = std::numbers::pi_v<float> * stack / stacks;  // from +z
    const float phi = 2 * std::numbers::pi_v<float> * slice / slices;
    return Eigen::Vector3f(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                           std::cos(theta));
  };
  for (int stack = 0; stack < stacks; ++stack) {
    for (int slice = 0; slice < slices; ++slice) {
      const Eigen::Vector3f a = point(slice, stack), b = point(slice, stack + 1);
      const Eigen::Vector3f c = point(slice + 1, stack + 1), d = point(slice + 1, stack);
      if (stack > 0) {
        AddCorner(data, a, a);
        AddCorner(data, b, b);
        AddCorner(data, d, d);
      }
      if (stack < stacks - 1) {
        AddCorner(data, d, d);
        AddCorner(data, b, b);
        AddCorner(data, c, c);
      }
    }
  }
  return data;
}

void DrawTriangles(const VertexData& data) {
  if (data.empty()) return;
  glInterleavedArrays(GL_N3F_V3F, 0, data.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(data.size() / 6));
}

// model matrix of a drawable: pose times the scale of its unit shape
Eigen::Matrix4d ModelMatrix(const Drawable& d) {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  switch (d.shape) {
    case Drawable::Shape::kBox:
      scale = d.half_extents;
      break;
    case Drawable::Shape::kCylinder:
      scale = {d.radius, d.radius, d.length};
      break;
    case Drawable::Shape::kSphere:
      scale = Eigen::Vector3d::Constant(d.radius);
      break;
    case Drawable::Shape::kMesh:
      scale = d.mesh_scale;
      break;
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = d.rotation * scale.asDiagonal();
  m.block<3, 1>(0, 3) = d.position;
  return m;
}

bool Drawn(const Drawable& d) {
  return d.position.allFinite() && d.rotation.allFinite() &&
         (d.shape != Drawable::Shape::kMesh || (d.mesh && !d.mesh->interleaved.empty()));
}

// per output pixel along one axis: the source pixels it covers and their weights (sum 4096)
struct Taps {
  std::vector<int> first;   // first source index per output index
  std::vector<int> count;   // number of source pixels per output index
  std::vector<int> weight;  // weights, `count` per output index, concatenated
  std::vector<int> offset;  // start of an output index's weights in `weight`
};

Taps AreaTaps(int source, int target) {
  Taps taps;
  const double scale = static_cast<double>(source) / target;
  for (int i = 0; i < target; ++i) {
    const double lo = i * scale, hi = (i + 1) * scale;
    const int first = static_cast<int>(std::floor(lo));
    const int last = std::min(source - 1, static_cast<int>(std::ceil(hi)) - 1);
    taps.first.push_back(first);
    taps.count.push_back(last - first + 1);
    taps.offset.push_back(static_cast<int>(taps.weight.size()));
    int total = 0;
    for (int s = first; s <= last; ++s) {
      const double overlap = std::min<double>(hi, s + 1) - std::max<double>(lo, s);
      const int w = static_cast<int>(std::lround(4096.0 * overlap / scale));
      taps.weight.push_back(w);
      total += w;
    }
    taps.weight[taps.offset.back()] += 4096 - total;  // exact normalisation
  }
  return taps;
}

// area-averages an RGBA drawing buffer (rows top to bottom) into an RGB image
void Downsample(const std::uint8_t* source, int width, int height, Image& image) {
  const int out_width = image.width();
  const int out_height = image.height();
  std::uint8_t* out = image.data();
  const std::size_t stride = static_cast<std::size_t>(width) * 4;
  if (width == out_width && height == out_height) {
    for (std::size_t i = 0, n = static_cast<std::size_t>(width) * height; i < n; ++i) {
      out[3 * i] = source[4 * i];
      out[3 * i + 1] = source[4 * i + 1];
      out[3 * i + 2] = source[4 * i + 2];
    }
    return;
  }
  if (width == 2 * out_width && height == 2 * out_height) {
    // the common 2x2 box
    for (int y = 0; y < out_height; ++y) {
      const std::uint8_t* a = source + static_cast<std::size_t>(2 * y) * stride;
      const std::uint8_t* b = a + stride;
      std::uint8_t* o = out + static_cast<std::size_t>(y) * out_width * 3;
      for (int x = 0; x < out_width; ++x, a += 8, b += 8, o += 3) {
        o[0] = static_cast<std::uint8_t>((a[0] + a[4] + b[0] + b[4] + 2) >> 2);
        o[1] = static_cast<std::uint8_t>((a[1] + a[5] + b[1] + b[5] + 2) >> 2);
        o[2] = static_cast<std::uint8_t>((a[2] + a[6] + b[2] + b[6] + 2) >> 2);
      }
    }
    return;
  }
  // separable area filter: rows first into 16-bit sums, then columns
  const Taps across = AreaTaps(width, out_width);
  const Taps down = AreaTaps(height, out_height);
  std::vector<std::uint16_t> rows(static_cast<std::size_t>(height) * out_width * 3);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = source + static_cast<std::size_t>(y) * stride;
    std::uint16_t* r = &rows[static_cast<std::size_t>(y) * out_width * 3];
    for (int x = 0; x < out_width; ++x) {
      unsigned sum[3] = {0, 0, 0};
      const int* w = &across.weight[across.offset[x]];
      const std::uint8_t* p = row + static_cast<std::size_t>(across.first[x]) * 4;
      for (int k = 0; k < across.count[x]; ++k, p += 4) {
        sum[0] += w[k] * p[0];
        sum[1] += w[k] * p[1];
        sum[2] += w[k] * p[2];
      }
      // keep 8 fractional bits: value * 256
      r[3 * x] = static_cast<std::uint16_t>((sum[0] + 8) >> 4);
      r[3 * x + 1] = static_cast<std::uint16_t>((sum[1] + 8) >> 4);
      r[3 * x + 2] = static_cast<std::uint16_t>((sum[2] + 8) >> 4);
    }
  }
  const std::size_t row_values = static_cast<std::size_t>(out_width) * 3;
  std::vector<std::uint32_t> sum(row_values);
  for (int y = 0; y < out_height; ++y) {
    std::fill(sum.begin(), sum.end(), 0u);
    const int* w = &down.weight[down.offset[y]];
    for (int k = 0; k < down.count[y]; ++k) {
      const std::uint16_t* r = &rows[static_cast<std::size_t>(down.first[y] + k) * row_values];
      for (std::size_t i = 0; i < row_values; ++i)
        sum[i] += static_cast<std::uint32_t>(w[k]) * r[i];
    }
    std::uint8_t* o = out + static_cast<std::size_t>(y) * row_values;
    for (std::size_t i = 0; i < row_values; ++i) {
      o[i] = static_cast<std::uint8_t>(std::min<std::uint32_t>(255, (sum[i] + (1u << 19)) >> 20));
    }
  }
}

}  // namespace

struct Renderer::Context {
  OSMesaContext osmesa = nullptr;
  std::vector<std::uint8_t> buffer;  // RGBA drawing buffer, rows top to bottom
  int buffer_width = 0;
  int buffer_height = 0;
  int max_side = 4096;
  std::string gl_renderer;
  VertexData box = MakeUnitBox();
  VertexData cylinder = MakeUnitCylinder(32);
  VertexData sphere = MakeUnitSphere(24, 14);

  // makes the context current on a width x height buffer
  void Bind(int width, int height) {
    const std::size_t bytes = static_cast<std::size_t>(width) * height * 4;
    const bool resized = width != buffer_width || height != buffer_height;
    if (resized) {
      buffer.assign(bytes, 0);
      buffer_width = width;
      buffer_height = height;
    }
    if (resized || OSMesaGetCurrentContext() != osmesa) {
      if (!OSMesaMakeCurrent(osmesa, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
        throw Error("OSMesa: cannot bind a " + std::to_string(width) + "x" +
                    std::to_string(height) + " drawing buffer");
      }
      OSMesaPixelStore(OSMESA_Y_UP, 0);
    }
  }

  void DrawShape(const Drawable& d) const {
    switch (d.shape) {
      case Drawable::Shape::kBox:
        DrawTriangles(box);
        break;
      case Drawable::Shape::kCylinder:
        DrawTriangles(cylinder);
        break;
      case Drawable::Shape::kSphere:
        DrawTriangles(sphere);
        break;
      case Drawable::Shape::kMesh:
        DrawTriangles(d.mesh->interleaved);
        break;
    }
  }
};

Renderer::Renderer(const RenderOptions& options)
    : options_(options), context_(std::make_unique<Context>()) {
  if (!(options_.supersample >= 1 && options_.supersample <= 4)) {
    throw Error("renderer: supersampling factor " + std::to_string(options_.supersample) +
                " is out of range (1..4)");
  }
  if (!options_.light_direction.allFinite() || options_.light_direction.z() <= 0) {
    throw Error("renderer: the light direction must point upwards (z > 0)");
  }
  context_->osmesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (context_->osmesa == nullptr) {
    throw Error("OSMesa: cannot create an off-screen GL context (is libosmesa6 installed?)");
  }
  context_->Bind(kMinImageSide, kMinImageSide);
  GLint max_width = 0, max_height = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_width);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_height);
  if (max_width > 0 && max_height > 0) context_->max_side = std::min(max_width, max_height);
  const GLubyte* name = glGetString(GL_RENDERER);
  context_->gl_renderer = name != nullptr ? reinterpret_cast<const char*>(name) : "unknown";
}

Renderer::~Renderer() {
  if (context_->osmesa == nullptr) return;
  if (OSMesaGetCurrentContext() == context_->osmesa) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context_->osmesa);
}

int Renderer::max_buffer_side() const { return context_->max_side; }

std::string Renderer::gl_renderer() const { return context_->gl_renderer; }

Image Renderer::Render(const Scene& scene, const CameraView& view, ImageSize size) {
  Image image;
  RenderInto(scene, view, size, image);
  return image;
}

void Renderer::RenderInto(const Scene& scene, const CameraView& view, ImageSize size,
                          Image& image) {
  ValidateImageSize(size, "render size");
  if (!view.eye.allFinite() || !view.centre.allFinite() || (view.eye - view.centre).norm() < 1e-9) {
    throw Error("renderer: the camera's eye and centre must be finite and distinct");
  }
  if (!(options_.supersample >= 1 && options_.supersample <= 4)) {
    throw Error("renderer: supersampling factor " + std::to_string(options_.supersample) +
                " is out of range (1..4)");
  }
  const double factor = std::max(
      1.0, std::min({options_.supersample, static_cast<double>(context_->max_side) / size.width,
                     static_cast<double>(context_->max_side) / size.height}));
  const int width = std::max(size.width, static_cast<int>(std::lround(size.width * factor)));
  const int height = std::max(size.height, static_cast<int>(std::lround(size.height * factor)));
  Context& gl = *context_;
  gl.Bind(width, height);

  glViewport(0, 0, width, height);
  glClearColor(scene.sky.r, scene.sky.g, scene.sky.b, 1);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_STENCIL_TEST);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);

  // projection and view
  const Eigen::Matrix4d projection = PerspectiveMatrix(
      view.fov_deg, static_cast<double>(size.width) / size.height, options_.near_m, options_.far_m);
  const Eigen::Matrix4d view_matrix = LookAtMatrix(view);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view_matrix.data());

  // one directional light plus ambient; material colour from glColor
  const Eigen::Vector3d light = options_.light_direction.normalized();
  const GLfloat light_position[4] = {static_cast<GLfloat>(light.x()),
                                     static_cast<GLfloat>(light.y()),
                                     static_cast<GLfloat>(light.z()), 0.0f};
  const GLfloat diffuse[4] = {options_.diffuse, options_.diffuse, options_.diffuse, 1};
  const GLfloat ambient[4] = {options_.ambient, options_.ambient, options_.ambient, 1};
  const GLfloat black[4] = {0, 0, 0, 1};
  const GLfloat specular[4] = {0.25f, 0.25f, 0.25f, 1};
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, light_position);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_AMBIENT, black);
  glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 24.0f);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);

  // ground: a large quad around the view centre; stencil 1 where it shows
  const double ground_half = 0.9 * options_.far_m;
  const double cx = view.centre.x(), cy = view.centre.y();
  // what the lighting makes of the ground's colour (glColor clamps the products to 1)
  const float ground_lit = options_.ambient + options_.diffuse * static_cast<float>(light.z());
  if (scene.ground.visible) {
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, black);
    glColor3f(scene.ground.colour.r, scene.ground.colour.g, scene.ground.colour.b);
    glBegin(GL_QUADS);
    glNormal3f(0, 0, 1);
    glVertex3d(cx - ground_half, cy - ground_half, 0);
    glVertex3d(cx + ground_half, cy - ground_half, 0);
    glVertex3d(cx + ground_half, cy + ground_half, 0);
    glVertex3d(cx - ground_half, cy + ground_half, 0);
    glEnd();
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_STENCIL_TEST);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);

    // target zones: flat translucent patches, lit like the ground
    glDisable(GL_LIGHTING);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const TargetZone& zone : scene.zones) {
      glColor4f(zone.colour.r * ground_lit, zone.colour.g * ground_lit, zone.colour.b * ground_lit,
                std::clamp(zone.opacity, 0.0f, 1.0f));
      if (zone.radius > 0) {
        glBegin(GL_TRIANGLE_FAN);
        glVertex3d(zone.centre.x(), zone.centre.y(), 0);
        constexpr int kSegments = 48;
        for (int i = 0; i <= kSegments; ++i) {
          const double a = 2 * std::numbers::pi * i / kSegments;
          glVertex3d(zone.centre.x() + zone.radius * std::cos(a),
                     zone.centre.y() + zone.radius * std::sin(a), 0);
        }
        glEnd();
      } else {
        const Eigen::Vector2d& c = zone.centre;
        const Eigen::Vector2d& h = zone.half_extents;
        glBegin(GL_QUADS);
        glVertex3d(c.x() - h.x(), c.y() - h.y(), 0);
        glVertex3d(c.x() + h.x(), c.y() - h.y(), 0);
        glVertex3d(c.x() + h.x(), c.y() + h.y(), 0);
        glVertex3d(c.x() - h.x(), c.y() + h.y(), 0);
        glEnd();
      }
    }

    // grid lines around the view centre
    const double spacing = scene.ground.grid_spacing;
    if (spacing > 0 && scene.ground.grid_extent > 0) {
      const int count = std::min(2000, static_cast<int>(scene.ground.grid_extent / spacing));
      const double x0 = std::round(cx / spacing) * spacing;
      const double y0 = std::round(cy / spacing) * spacing;
      const double extent = count * spacing;
      glLineWidth(static_cast<float>(std::max(1.0, std::round(factor))));
      glColor4f(scene.ground.line_colour.r * ground_lit, scene.ground.line_colour.g * ground_lit,
                scene.ground.line_colour.b * ground_lit, 1.0f);
      glBegin(GL_LINES);
      for (int i = -count; i <= count; ++i) {
        glVertex3d(x0 + i * spacing, y0 - extent, 0);
        glVertex3d(x0 + i * spacing, y0 + extent, 0);
        glVertex3d(x0 - extent, y0 + i * spacing, 0);
        glVertex3d(x0 + extent, y0 + i * spacing, 0);
      }
      glEnd();
      glLineWidth(1.0f);
    }

    // planar projected shadows: every ground pixel darkened at most once (stencil 1 -> 2)
    if (options_.shadows) {
      Eigen::Matrix4d flatten = Eigen::Matrix4d::Identity();
      flatten(0, 2) = -light.x() / light.z();
      flatten(1, 2) = -light.y() / light.z();
      flatten(2, 2) = 0;
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(GL_EQUAL, 1, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(-1.0f, -1.0f);
      glColor4f(0, 0, 0, std::clamp(options_.shadow_opacity, 0.0f, 1.0f));
      for (const Drawable& d : scene.drawables) {
        if (!Drawn(d)) continue;
        const Eigen::Matrix4d m = view_matrix * flatten * ModelMatrix(d);
        glLoadMatrixd(m.data());
        gl.DrawShape(d);
      }
      glLoadMatrixd(view_matrix.data());
      glDisable(GL_POLYGON_OFFSET_FILL);
      glDisable(GL_STENCIL_TEST);
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glEnable(GL_LIGHTING);
  }

  // the solids, lit; closed unit shapes cull back faces, meshes are lit on both sides
  for (const Drawable& d : scene.drawables) {
    if (!Drawn(d)) continue;
    const Colour c = DrawableColour(d, options_.colour_mode);
    glColor3f(c.r, c.g, c.b);
    const bool mesh = d.shape == Drawable::Shape::kMesh;
    if (mesh) {
      glDisable(GL_CULL_FACE);
      glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
    }
    const Eigen::Matrix4d m = view_matrix * ModelMatrix(d);
    glLoadMatrixd(m.data());
    gl.DrawShape(d);
    if (mesh) glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  }
  glDisable(GL_CULL_FACE);
  glFinish();
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    throw std::runtime_error("renderer: OpenGL error " + std::to_string(error));
  }

  if (image.size() != size) image = Image(size.width, size.height);
  Downsample(gl.buffer.data(), width, height, image);
}

}  // namespace robot3d::render
