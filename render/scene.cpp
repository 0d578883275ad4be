#include "render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace magnav::render {

namespace {

using Vec3f = Eigen::Vector3f;

// Interleaved vertex: position (3), normal (3), colour (3).
void push(std::vector<float>& v, const Vec3f& p, const Vec3f& n, const std::array<float, 3>& c) {
  v.insert(v.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), c[0], c[1], c[2]});
}

void quad(std::vector<float>& v, const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d,
          const std::array<float, 3>& col) {
  const Vec3f n = (b - a).cross(c - a).normalized();
  for (const Vec3f* p : {&a, &b, &c, &a, &c, &d}) push(v, *p, n, col);
}

// An axis-aligned box given by its centre and half sizes, in the robot's body frame.
void box(std::vector<float>& v, const Vec3f& c, const Vec3f& h, const std::array<float, 3>& col) {
  const float x0 = c.x() - h.x(), x1 = c.x() + h.x(), y0 = c.y() - h.y(), y1 = c.y() + h.y(), z0 = c.z() - h.z(),
              z1 = c.z() + h.z();
  quad(v, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, col);  // top
  quad(v, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}, {x0, y0, z0}, col);  // bottom
  quad(v, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, col);  // front
  quad(v, {x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, col);  // back
  quad(v, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, col);  // right
  quad(v, {x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, col);  // left
}

// A wheel: a cylinder about the body y axis at lateral offset y, with a light spoke mark so
// that its rotation shows.
void wheel(std::vector<float>& v, float y, float r, float half_w) {
  const int n = 32;
  for (int i = 0; i < n; ++i) {
    const float a0 = static_cast<float>(2 * kPi * i / n), a1 = static_cast<float>(2 * kPi * (i + 1) / n);
    const Vec3f p0{r * std::cos(a0), 0, r * std::sin(a0)}, p1{r * std::cos(a1), 0, r * std::sin(a1)};
    const Vec3f yo{0, y - half_w, 0}, yi{0, y + half_w, 0};
    quad(v, p0 + yo, p1 + yo, p1 + yi, p0 + yi, Colors::wheel);
    const auto cap = i == 0 ? Colors::sensor : Colors::wheel;  // one bright sector: the spoke
    for (const Vec3f& side : {yo, yi}) {
      const Vec3f normal{0, side.y() > y ? 1.0f : -1.0f, 0};
      push(v, side, normal, cap);
      push(v, p0 + side, normal, cap);
      push(v, p1 + side, normal, cap);
    }
  }
}

GLuint compile(const GlApi& g, GLenum type, const char* src) {
  GLuint s = g.CreateShader(type);
  g.ShaderSource(s, 1, &src, nullptr);
  g.CompileShader(s);
  GLint ok = 0;
  g.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    g.GetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader: ") + log);
  }
  return s;
}

// One directional light (the room's, high and to one side) with ambient, per-pixel
// Lambert shading, and Blinn-Phong highlights on `glossy` parts: the robot's (a lab floor
// and tape are matte, and a highlight over a floor that fills the frame is fragment work
// for nothing); `unlit` draws a colour as it is (light pools, the path); `shadow` draws
// translucent black (the robot's shadow, projected onto the floor).
const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
uniform mat4 mvp;
uniform mat4 model;
out vec3 v_normal;
out vec3 v_color;
out vec3 v_world;
void main() {
  gl_Position = mvp * vec4(position, 1.0);
  v_normal = mat3(model) * normal;
  v_color = color;
  v_world = (model * vec4(position, 1.0)).xyz;
})";

// The share of a surface's colour lit whatever its angle to the light; the rest follows
// Lambert's cosine. The fragment shader and the floor's clear colour both use it.
constexpr float kAmbient = 0.38f;

// The fragment shader's body; fragment_shader_source() puts AMBIENT before it.
const char* kFragmentBody = R"(
in vec3 v_normal;
in vec3 v_color;
in vec3 v_world;
uniform float unlit;
uniform float shadow;
uniform float glossy;
uniform vec3 light_dir;
uniform vec3 eye;
out vec4 frag;
void main() {
  if (shadow > 0.5) {
    frag = vec4(0.0, 0.0, 0.0, 0.32);
    return;
  }
  vec3 n = normalize(v_normal);
  vec3 l = normalize(light_dir);
  float diffuse = max(dot(n, l), 0.0);
  vec3 lit = v_color * (AMBIENT + (1.0 - AMBIENT) * diffuse);
  if (glossy > 0.5 && diffuse > 0.0) {
    vec3 h = normalize(l + normalize(eye - v_world));
    lit += vec3(0.22 * pow(max(dot(n, h), 0.0), 40.0));
  }
  frag = vec4(mix(lit, v_color, unlit), 1.0);
})";

std::string fragment_shader_source() {
  char define[64];
  std::snprintf(define, sizeof define, "#version 330 core\n#define AMBIENT %.9g", static_cast<double>(kAmbient));
  return define + std::string(kFragmentBody);
}

// Where the light comes from (toward it, world frame): the shading's and the shadow's.
const Vec3f kLightDir = Vec3f(0.35f, 0.25f, 0.9f).normalized();

// Projects a point onto the floor plane (lifted by `z_mm`) along the light: the shadow of
// anything above a flat floor, exact for it (a shadow map would give the same there).
Eigen::Matrix4f floor_shadow_projection(float z_mm) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 2) = -kLightDir.x() / kLightDir.z();
  m(1, 2) = -kLightDir.y() / kLightDir.z();
  m(2, 2) = 0.0f;
  m(2, 3) = z_mm;
  return m;
}

Eigen::Matrix4f look_at(const Vec3f& eye, const Vec3f& target, const Vec3f& up) {
  const Vec3f f = (target - eye).normalized(), s = f.cross(up).normalized(), u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

}  // namespace

cv::Point2f Camera::project(const Vec3f& p, int w, int h) const {
  const Eigen::Vector4f c = projection * view * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
  const float x = c.x() / c.w(), y = c.y() / c.w();
  return {(x * 0.5f + 0.5f) * static_cast<float>(w), (1.0f - (y * 0.5f + 0.5f)) * static_cast<float>(h)};
}

namespace {

Camera ortho_down(double x0, double x1, double y0, double y1, int w, int h) {
  // Keep square pixels: widen the tighter axis.
  const double aspect = static_cast<double>(w) / h;
  if ((x1 - x0) / (y1 - y0) < aspect) {
    const double extra = ((y1 - y0) * aspect - (x1 - x0)) / 2;
    x0 -= extra, x1 += extra;
  } else {
    const double extra = ((x1 - x0) / aspect - (y1 - y0)) / 2;
    y0 -= extra, y1 += extra;
  }
  Camera c;
  c.view = look_at({static_cast<float>((x0 + x1) / 2), static_cast<float>((y0 + y1) / 2), 2000.0f},
                   {static_cast<float>((x0 + x1) / 2), static_cast<float>((y0 + y1) / 2), 0.0f}, {0, 1, 0});
  const float hw = static_cast<float>((x1 - x0) / 2), hh = static_cast<float>((y1 - y0) / 2), n = 1.0f, f = 4000.0f;
  c.projection << 1 / hw, 0, 0, 0, 0, 1 / hh, 0, 0, 0, 0, -2 / (f - n), -(f + n) / (f - n), 0, 0, 0, 1;
  return c;
}

}  // namespace

Camera top_camera(const Track& track, int w, int h, double margin) {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  auto grow = [&](double x, double y, double r) {
    x0 = std::min(x0, x - r), x1 = std::max(x1, x + r), y0 = std::min(y0, y - r), y1 = std::max(y1, y + r);
  };
  for (const Vec2& p : track_polyline(track, 20.0)) grow(p.x_mm, p.y_mm, margin);
  for (const TrackBranch& b : track.branches)
    for (const Vec2& p : track_polyline(b.path, 20.0)) grow(p.x_mm, p.y_mm, margin);
  for (const LightZone& z : track.light_zones) grow(z.centre.x_mm, z.centre.y_mm, z.radius_mm + 20);
  return ortho_down(x0, x1, y0, y1, w, h);
}

Camera top_camera_at(Vec2 c, double span, int w, int h) {
  const double half_h = span / 2 * h / w;
  return ortho_down(c.x_mm - span / 2, c.x_mm + span / 2, c.y_mm - half_h, c.y_mm + half_h, w, h);
}

std::vector<RobotPose> poses_from_telemetry(const TelemetryTable& t, double steps_per_rev) {
  std::vector<RobotPose> out;
  const auto* time = t.column("t_s");
  const auto* x = t.column("x_mm");
  const auto* y = t.column("y_mm");
  const auto* h = t.column("heading_rad");
  const auto* pitch = t.column("pitch_true_deg") ? t.column("pitch_true_deg") : t.column("pitch_deg");
  const auto* vl = t.column("v_left_sps");
  const auto* vr = t.column("v_right_sps");
  if (!time || !x || !y || !h) return out;
  double wl = 0, wr = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (i > 0 && vl && vr) {
      const double dt = (*time)[i] - (*time)[i - 1];
      wl += wheel_turn_rad((*vl)[i - 1], dt, steps_per_rev);
      wr += wheel_turn_rad((*vr)[i - 1], dt, steps_per_rev);
    }
    out.push_back({(*x)[i], (*y)[i], (*h)[i], pitch ? (*pitch)[i] * kPi / 180 : 0.0, wl, wr});
  }
  return out;
}

Eigen::Affine3f axle_to_world(const RobotPose& pose, const RobotLook& look) {
  Eigen::Affine3f body = Eigen::Affine3f::Identity();
  body.translate(
      Vec3f(static_cast<float>(pose.x_mm), static_cast<float>(pose.y_mm), static_cast<float>(look.wheel_radius_mm)));
  body.rotate(Eigen::AngleAxisf(static_cast<float>(pose.heading_rad), Vec3f::UnitZ()));
  return body;
}

Eigen::Affine3f chassis_to_world(const RobotPose& pose, const RobotLook& look) {
  Eigen::Affine3f chassis = axle_to_world(pose, look);
  chassis.rotate(Eigen::AngleAxisf(static_cast<float>(pose.pitch_rad), Vec3f::UnitY()));
  return chassis;
}

Camera perspective_camera(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, double fov_deg, int w, int h) {
  Camera cam;
  cam.view = look_at(eye, target, {0, 0, 1});
  const float fov = static_cast<float>(fov_deg * kPi / 180.0), aspect = static_cast<float>(w) / static_cast<float>(h),
              n = 20.0f, f = 8000.0f;
  const float t = 1.0f / std::tan(fov / 2);
  cam.projection << t / aspect, 0, 0, 0, 0, t, 0, 0, 0, 0, -(f + n) / (f - n), -2 * f * n / (f - n), 0, 0, -1, 0;
  return cam;
}

Camera chase_camera(const RobotPose& pose, int w, int h) {
  const float c = static_cast<float>(std::cos(pose.heading_rad)), s = static_cast<float>(std::sin(pose.heading_rad));
  const Vec3f robot{static_cast<float>(pose.x_mm), static_cast<float>(pose.y_mm), 60.0f};
  // High behind the robot, looking down past it: the robot sits in the lower part of the
  // frame and the track ahead (to ~500 mm) above it, not hidden by its body.
  return perspective_camera(robot + Vec3f{-300 * c, -300 * s, 800}, robot + Vec3f{330 * c, 330 * s, -60}, 50.0, w, h);
}

SceneRenderer::SceneRenderer(OffscreenGl& gl, const Track& track, bool magnetic) : gl_(gl) {
  gl.make_current();
  const GlApi& g = gl.gl();
  GLuint vs = compile(g, GL_VERTEX_SHADER, kVertex),
         fs = compile(g, GL_FRAGMENT_SHADER, fragment_shader_source().c_str());
  program_ = g.CreateProgram();
  g.AttachShader(program_, vs);
  g.AttachShader(program_, fs);
  g.LinkProgram(program_);
  GLint ok = 0;
  g.GetProgramiv(program_, GL_LINK_STATUS, &ok);
  g.DeleteShader(vs);
  g.DeleteShader(fs);
  if (!ok) throw std::runtime_error("shader program did not link");
  u_mvp_ = g.GetUniformLocation(program_, "mvp");
  u_model_ = g.GetUniformLocation(program_, "model");
  u_unlit_ = g.GetUniformLocation(program_, "unlit");
  u_shadow_ = g.GetUniformLocation(program_, "shadow");
  u_glossy_ = g.GetUniformLocation(program_, "glossy");
  u_light_ = g.GetUniformLocation(program_, "light_dir");
  u_eye_ = g.GetUniformLocation(program_, "eye");

  // The line as a ribbon along the centreline, a hair above the floor. The floor itself is
  // not drawn: it is flat, matte and lit by a directional light, so every pixel of it has
  // one colour, which the frame is cleared to (no fragment work over the whole image).
  std::vector<float> v;
  const float hw = static_cast<float>(track.line_width_mm / 2), z = magnetic ? 2.0f : 0.3f;
  const auto col = magnetic ? Colors::strip : Colors::tape;
  // The main line and every branch's strip (a track with junctions).
  std::vector<const Track*> lines = {&track};
  for (const TrackBranch& b : track.branches) lines.push_back(&b.path);
  for (const Track* line : lines) {
    const auto pts = track_polyline(*line, 5.0);
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const Vec3f a{static_cast<float>(pts[i - 1].x_mm), static_cast<float>(pts[i - 1].y_mm), z};
      const Vec3f b{static_cast<float>(pts[i].x_mm), static_cast<float>(pts[i].y_mm), z};
      const Vec3f d = (b - a).normalized(), n{-d.y(), d.x(), 0};
      // Extend each piece by half a width so that sharp corners are filled.
      const Vec3f a2 = a - d * hw, b2 = b + d * hw;
      quad(v, a2 - n * hw, b2 - n * hw, b2 + n * hw, a2 + n * hw, col);
    }
  }
  world_ = upload(v, GL_TRIANGLES);
  // Light pools: unlit bright discs over the floor, brightness growing with lux.
  std::vector<float> l;
  for (const LightZone& zone : track.light_zones) {
    const float k = static_cast<float>(std::min(1.0, zone.lux / 20000.0));
    const std::array<float, 3> glow{1.0f, 0.97f, 0.80f - 0.2f * k};
    const int n = 64;
    const Vec3f c{static_cast<float>(zone.centre.x_mm), static_cast<float>(zone.centre.y_mm), 0.15f};
    // Full glow to the zone's radius less half its edge, then a ring fading to the floor's
    // colour across the edge band (the track's own smoothstep edge, at least 40 mm).
    const float edge = static_cast<float>(std::max(40.0, zone.edge_mm));
    const float r_in = std::max(1.0f, static_cast<float>(zone.radius_mm) - edge / 2), r_out = r_in + edge;
    for (int i = 0; i < n; ++i) {
      const float a0 = static_cast<float>(2 * kPi * i / n), a1 = static_cast<float>(2 * kPi * (i + 1) / n);
      const Vec3f d0{std::cos(a0), std::sin(a0), 0}, d1{std::cos(a1), std::sin(a1), 0};
      push(l, c, {0, 0, 1}, glow);
      push(l, c + r_in * d0, {0, 0, 1}, glow);
      push(l, c + r_in * d1, {0, 0, 1}, glow);
      const Vec3f in0 = c + r_in * d0, in1 = c + r_in * d1, out0 = c + r_out * d0, out1 = c + r_out * d1;
      push(l, in0, {0, 0, 1}, glow);
      push(l, out0, {0, 0, 1}, Colors::floor);
      push(l, out1, {0, 0, 1}, Colors::floor);
      push(l, in0, {0, 0, 1}, glow);
      push(l, out1, {0, 0, 1}, Colors::floor);
      push(l, in1, {0, 0, 1}, glow);
    }
  }
  light_ = upload(l, GL_TRIANGLES);
}

void SceneRenderer::release_robot() {
  if (!robot_) return;
  const GlApi& g = gl_.gl();
  for (Mesh* m : {&robot_body_, &robot_wheels_[0], &robot_wheels_[1]}) {
    g.DeleteBuffers(1, &m->vbo);
    g.DeleteVertexArrays(1, &m->vao);
  }
  robot_ = false;
}

SceneRenderer::~SceneRenderer() {
  gl_.make_current();
  release_robot();
  const GlApi& g = gl_.gl();
  for (Mesh* m : {&world_, &light_}) {
    g.DeleteBuffers(1, &m->vbo);
    g.DeleteVertexArrays(1, &m->vao);
  }
  g.DeleteProgram(program_);
}

SceneRenderer::Mesh SceneRenderer::upload(const std::vector<float>& v, unsigned mode) {
  const GlApi& g = gl_.gl();
  Mesh m;
  m.mode = mode;
  m.count = static_cast<int>(v.size() / 9);
  g.GenVertexArrays(1, &m.vao);
  g.BindVertexArray(m.vao);
  g.GenBuffers(1, &m.vbo);
  g.BindBuffer(GL_ARRAY_BUFFER, m.vbo);
  g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
  for (unsigned i = 0; i < 3; ++i) {
    g.VertexAttribPointer(i, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float), reinterpret_cast<void*>(i * 3 * sizeof(float)));
    g.EnableVertexAttribArray(i);
  }
  return m;
}

void SceneRenderer::draw(const Mesh& m, const Eigen::Matrix4f& model, const Camera& cam, float unlit) {
  if (m.count == 0) return;
  const GlApi& g = gl_.gl();
  // Drawn upside down (clip y negated): GL's first row is then the image's top, and the
  // read-back needs no flip. Nothing is culled, so the reversed winding changes nothing.
  const Eigen::Matrix4f mvp = Eigen::Vector4f(1, -1, 1, 1).asDiagonal() * cam.projection * cam.view * model;
  g.UniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp.data());
  g.UniformMatrix4fv(u_model_, 1, GL_FALSE, model.data());
  g.Uniform1f(u_unlit_, unlit);
  g.Uniform1f(u_shadow_, shadow_pass_ ? 1.0f : 0.0f);
  g.Uniform1f(u_glossy_, glossy_ ? 1.0f : 0.0f);
  g.BindVertexArray(m.vao);
  g.DrawArrays(m.mode, 0, m.count);
}

cv::Mat SceneRenderer::render(const Camera& cam, const RobotPose& pose, const RobotLook& look,
                              const std::vector<Vec2>& path) {
  const GlApi& g = gl_.gl();
  gl_.begin_frame();
  const float floor_light =
      kAmbient + (1.0f - kAmbient) * std::max(kLightDir.z(), 0.0f);  // the shader's Lambert term on z up
  g.ClearColor(Colors::floor[0] * floor_light, Colors::floor[1] * floor_light, Colors::floor[2] * floor_light, 1.0f);
  g.ClearStencil(0);
  g.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  g.Enable(GL_DEPTH_TEST);
  g.DepthFunc(GL_LEQUAL);
  g.UseProgram(program_);
  g.Uniform3fv(u_light_, 1, kLightDir.data());
  const Eigen::Vector3f eye = cam.view.inverse().block<3, 1>(0, 3);
  g.Uniform3fv(u_eye_, 1, eye.data());
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
  draw(world_, identity, cam, 0.0f);
  draw(light_, identity, cam, 1.0f);

  // The path so far as a thin ribbon just above the floor.
  std::vector<float> p;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3f a{static_cast<float>(path[i - 1].x_mm), static_cast<float>(path[i - 1].y_mm), 2.5f};
    const Vec3f b{static_cast<float>(path[i].x_mm), static_cast<float>(path[i].y_mm), 2.5f};
    if ((b - a).norm() < 1e-3f) continue;
    const Vec3f d = (b - a).normalized(), n{-d.y() * 2.5f, d.x() * 2.5f, 0};
    quad(p, a - n, b - n, b + n, a + n, Colors::path);
  }
  Mesh path_mesh = upload(p, GL_TRIANGLES);
  draw(path_mesh, identity, cam, 1.0f);

  const Eigen::Affine3f body = axle_to_world(pose, look);
  const Eigen::Affine3f chassis = chassis_to_world(pose, look);
  // The robot's meshes depend only on its look: built once, reused every frame.
  if (!robot_ || !(robot_look_ == look)) {
    release_robot();
    const RobotShape model = robot_shape(look);
    std::vector<float> parts;
    for (const RobotPart& part : model.parts) box(parts, part.centre_mm, part.half_mm, part.colour);
    robot_body_ = upload(parts, GL_TRIANGLES);
    for (int side = 0; side < 2; ++side) {
      std::vector<float> w;
      wheel(w, static_cast<float>(model.wheel_y_mm[side]), static_cast<float>(model.wheel_radius_mm),
            static_cast<float>(model.wheel_half_width_mm));
      robot_wheels_[side] = upload(w, GL_TRIANGLES);
    }
    robot_ = true;
    robot_look_ = look;
  }
  Eigen::Matrix4f wheel_models[2];
  for (int side = 0; side < 2; ++side) {
    Eigen::Affine3f wt = body;
    // Wheels turn with the body's pitch plus their own angle relative to it.
    const double angle = pose.pitch_rad + (side == 0 ? pose.wheel_left_rad : pose.wheel_right_rad);
    wt.rotate(Eigen::AngleAxisf(static_cast<float>(angle), Vec3f::UnitY()));
    wheel_models[side] = wt.matrix();
  }
  // The shadow first, on the floor over the line and the light pools and under the path
  // (2.2 mm up): each pixel darkened once (the stencil counts it), nothing written to depth.
  const Eigen::Matrix4f onto_floor = floor_shadow_projection(2.2f);
  g.Enable(GL_STENCIL_TEST);
  g.StencilFunc(GL_EQUAL, 0, 0xFF);
  g.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  g.Enable(GL_BLEND);
  g.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  g.DepthMask(GL_FALSE);
  shadow_pass_ = true;
  draw(robot_body_, onto_floor * chassis.matrix(), cam, 0.0f);
  for (int side = 0; side < 2; ++side) draw(robot_wheels_[side], onto_floor * wheel_models[side], cam, 0.0f);
  shadow_pass_ = false;
  g.DepthMask(GL_TRUE);
  g.Disable(GL_BLEND);
  g.Disable(GL_STENCIL_TEST);
  glossy_ = true;
  draw(robot_body_, chassis.matrix(), cam, 0.0f);
  for (int side = 0; side < 2; ++side) draw(robot_wheels_[side], wheel_models[side], cam, 0.0f);
  glossy_ = false;
  g.DeleteBuffers(1, &path_mesh.vbo);
  g.DeleteVertexArrays(1, &path_mesh.vao);
  return gl_.read_bgr(/*drawn_upside_down=*/true);
}

}  // namespace magnav::render
