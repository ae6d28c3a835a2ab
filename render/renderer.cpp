#include "huecap/render/renderer.hpp"

#include <GL/osmesa.h>
#include <GL/glcorearb.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <optional>
#include <Eigen/LU>
#include <opencv2/imgproc.hpp>
#include <string>

#include "huecap/error.hpp"
#include "shape_layer.hpp"
#include "shape_meshes.hpp"

namespace huecap::render {

namespace {

using detail::ShapeMesh;
using detail::ShapeVertex;

// One vertex shader for every program: shapes are instanced (a model matrix, a capsule axis and
// a linear colour per instance); the ground and triangle meshes set those as constant
// attributes. gl_Position is invariant so the depth-only passes reproduce the picture's depths
// exactly (the visibility tests compare them for equality).
const char* const kVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in float end;
layout(location = 3) in vec4 model0;
layout(location = 4) in vec4 model1;
layout(location = 5) in vec4 model2;
layout(location = 6) in vec4 model3;
layout(location = 7) in vec3 axis;
layout(location = 8) in vec3 linear_colour;
uniform mat4 view_projection;
invariant gl_Position;
out vec3 world_normal;
out vec3 world_position;
flat out vec3 albedo;
void main() {
    mat4 model = mat4(model0, model1, model2, model3);
    vec4 w = model * vec4(position, 1.0) + vec4(end * axis, 0.0);
    world_position = w.xyz;
    // Uniform scale (spheres, capsules, meshes) or axis-aligned face normals (boxes): the
    // model's own linear part turns normals the right way; the fragment normalises.
    world_normal = mat3(model) * normal;
    albedo = linear_colour;
    gl_Position = view_projection * w;
}
)";

const char* const kSrgb = R"(
vec3 to_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
)";

// Lit shapes in linear light, written sRGB-encoded: directional light, sky/ground ambient,
// a little specular. Open shapes (meshes) are lit on both sides.
const char* const kLitFragment = R"(
in vec3 world_normal;
in vec3 world_position;
flat in vec3 albedo;
uniform vec3 towards_light;
uniform vec4 light;  // directional, sky ambient, ground ambient, specular
uniform vec3 eye;
out vec4 fragment;
void main() {
    vec3 n = normalize(world_normal);
    if (!gl_FrontFacing) n = -n;
    float diffuse = light.x * max(dot(n, towards_light), 0.0);
    float ambient = mix(light.z, light.y, 0.5 + 0.5 * n.y);
    vec3 lit = albedo * (diffuse + ambient);
    if (light.w > 0.0) {
        vec3 v = normalize(eye - world_position);
        // x^40 by squaring (x^32 x^8): exact, and cheaper than pow's exp2(40 log2 x) per pixel.
        float x = max(dot(n, normalize(towards_light + v)), 0.0);
        float x2 = x * x, x4 = x2 * x2, x8 = x4 * x4, x32 = x8 * x8 * x8 * x8;
        lit += vec3(light.w * x32 * x8);
    }
    fragment = vec4(to_srgb(lit), 1.0);
}
)";

// The ground: a flat plane under constant light, so only the anti-aliased grid varies; its
// two lit colours (linear) come in as uniforms. Alpha is how much of the pixel the ground's
// square covers, for the layered backdrop, which blends the square's edge into the background
// (pixels whose centre is outside the square are not drawn, so the ramp starts at one half);
// elsewhere the edge given is far outside and alpha 1.
const char* const kGroundLines = R"(
in vec3 world_position;
uniform float grid_spacing;
uniform vec3 ground_square;  // centre x, z and half extent, metres
out vec4 fragment;
float edge_coverage() {
    vec2 d = abs(world_position.xz - ground_square.xy);
    float inside = ground_square.z - max(d.x, d.y);
    return clamp(inside / max(fwidth(inside), 1e-6) + 0.5, 0.0, 1.0);
}
float on_grid_line() {
    vec2 g = world_position.xz / grid_spacing;
    vec2 w = fwidth(g);
    vec2 d = abs(fract(g - 0.5) - 0.5) / max(w, vec2(1e-6));
    float on_line = 1.0 - min(min(d.x, d.y), 1.0);
    // Lines closer than about two pixels would alias into moire: fade them out.
    return on_line * clamp(1.6 - 2.0 * max(w.x, w.y), 0.0, 1.0);
}
)";
const char* const kGroundExact = R"(
uniform vec3 ground_lit;
uniform vec3 line_lit;
void main() { fragment = vec4(to_srgb(mix(ground_lit, line_lit, on_grid_line())), edge_coverage()); }
)";
// The same colours without a power per pixel: the sRGB encoding of mix(ground, line, t) is a
// smooth curve in t, given as a cubic fitted on the CPU (see ground_srgb_cubic). The ground
// covers much of the image, and the encoding was a third of its cost.
const char* const kGroundCubic = R"(
uniform vec3 srgb_cubic[4];
void main() {
    float t = on_grid_line();
    fragment = vec4(srgb_cubic[0] + t * (srgb_cubic[1] + t * (srgb_cubic[2] + t * srgb_cubic[3])), edge_coverage());
}
)";

const char* const kDepthFragment = R"(
void main() {}
)";

// Transparent: the layered pass's ground, which leaves the backdrop showing where it is in front.
const char* const kTransparentFragment = R"(
out vec4 fragment;
void main() { fragment = vec4(0.0); }
)";

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

Colour to_linear(const Colour& c) { return {srgb_to_linear(c.x()), srgb_to_linear(c.y()), srgb_to_linear(c.z())}; }

// kSrgb's to_srgb, one channel.
double linear_to_srgb(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c < 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

// Per channel, the cubic in t through to_srgb(mix(base, line, t)) at t = 0, 1/3, 2/3, 1, as
// coefficients of 1, t, t^2, t^3; nullopt when it strays more than a fifth of an 8-bit level from
// the exact curve (then the exact shader draws the ground).
std::optional<std::array<Eigen::Vector3f, 4>> ground_srgb_cubic(const Colour& base, const Colour& line) {
    Eigen::Matrix4d vandermonde;
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) vandermonde(i, k) = std::pow(i / 3.0, k);
    const auto lu = vandermonde.fullPivLu();
    std::array<Eigen::Vector3f, 4> cubic;
    for (int c = 0; c < 3; ++c) {
        const auto exact = [&](double t) { return linear_to_srgb(base[c] + t * (double(line[c]) - base[c])); };
        const Eigen::Vector4d y(exact(0), exact(1 / 3.0), exact(2 / 3.0), exact(1));
        const Eigen::Vector4d k = lu.solve(y);
        for (int j = 0; j <= 64; ++j) {
            const double t = j / 64.0;
            if (std::abs(k[0] + t * (k[1] + t * (k[2] + t * k[3])) - exact(t)) > 0.2 / 255) return std::nullopt;
        }
        for (int i = 0; i < 4; ++i) cubic[static_cast<std::size_t>(i)][c] = static_cast<float>(k[i]);
    }
    return cubic;
}

GLuint compile(GLenum type, const std::string& source) {
    GLuint s = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        std::array<char, 4096> log{};
        glGetShaderInfoLog(s, static_cast<GLsizei>(log.size()), nullptr, log.data());
        throw Error(std::string("renderer: shader does not compile: ") + log.data());
    }
    return s;
}

GLuint link(const std::string& fragment_body) {
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, std::string("#version 330 core\n") + kSrgb + fragment_body);
    const GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) throw Error("renderer: shader program does not link");
    return program;
}

// Per instance: model matrix columns, capsule axis (b - a), linear colour.
struct Instance {
    float model[16];
    float axis[4];
    float colour[4];
};
constexpr GLuint kFirstInstanceAttribute = 3;
constexpr GLuint kInstanceAttributes = 6;

// A unit shape uploaded once: its vertices, indices and a vertex array whose instance
// attributes read the shared instance buffer.
struct GpuShape {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei index_count = 0;
};

GpuShape upload(const ShapeMesh& mesh, GLuint instance_buffer) {
    GpuShape m;
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    glGenBuffers(1, &m.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(ShapeVertex)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &m.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(unsigned)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ShapeVertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ShapeVertex),
                          reinterpret_cast<const void*>(offsetof(ShapeVertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(ShapeVertex),
                          reinterpret_cast<const void*>(offsetof(ShapeVertex, end)));
    glBindBuffer(GL_ARRAY_BUFFER, instance_buffer);
    for (GLuint a = kFirstInstanceAttribute; a < kFirstInstanceAttribute + kInstanceAttributes; ++a) {
        glEnableVertexAttribArray(a);
        glVertexAttribDivisor(a, 1);
    }
    glBindVertexArray(0);
    m.index_count = static_cast<GLsizei>(mesh.indices.size());
    return m;
}

// Points a shape's instance attributes at instance `first` of the bound instance buffer.
void point_instances(const GpuShape& shape, GLuint instance_buffer, int first) {
    glBindVertexArray(shape.vao);
    glBindBuffer(GL_ARRAY_BUFFER, instance_buffer);
    const std::size_t base = static_cast<std::size_t>(first) * sizeof(Instance);
    for (GLuint k = 0; k < 4; ++k)
        glVertexAttribPointer(kFirstInstanceAttribute + k, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                              reinterpret_cast<const void*>(base + offsetof(Instance, model) + 4 * k * sizeof(float)));
    glVertexAttribPointer(kFirstInstanceAttribute + 4, 3, GL_FLOAT, GL_FALSE, sizeof(Instance),
                          reinterpret_cast<const void*>(base + offsetof(Instance, axis)));
    glVertexAttribPointer(kFirstInstanceAttribute + 5, 3, GL_FLOAT, GL_FALSE, sizeof(Instance),
                          reinterpret_cast<const void*>(base + offsetof(Instance, colour)));
}

void draw_instances(const GpuShape& shape, GLuint instance_buffer, int first, int count) {
    point_instances(shape, instance_buffer, first);
    glDrawElementsInstanced(GL_TRIANGLES, shape.index_count, GL_UNSIGNED_INT, nullptr, count);
}

// Constant instance attributes, for shapes drawn once without the instance buffer.
void set_constant_instance(const Eigen::Matrix4f& model, const Colour& linear) {
    for (GLuint k = 0; k < 4; ++k) glVertexAttrib4fv(kFirstInstanceAttribute + k, model.col(k).data());
    glVertexAttrib3f(kFirstInstanceAttribute + 4, 0.f, 0.f, 0.f);
    glVertexAttrib3fv(kFirstInstanceAttribute + 5, linear.data());
}

// A Scene::meshes entry's buffers, kept from frame to frame: positions and normals are
// re-sent every frame (a skinned mesh moves), indices only when they change.
struct StreamedMesh {
    GLuint vao = 0, vbo = 0, ibo = 0;
    std::vector<std::uint32_t> indices;

    void fill(const TriangleMesh& mesh) {
        if (!vao) {
            glGenVertexArrays(1, &vao);
            glGenBuffers(1, &vbo);
            glGenBuffers(1, &ibo);
        }
        glBindVertexArray(vao);
        const auto bytes = static_cast<GLsizeiptr>(mesh.positions.size() * sizeof(Eigen::Vector3f));
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glBufferData(GL_ARRAY_BUFFER, 2 * bytes, nullptr, GL_STREAM_DRAW);
        glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, mesh.positions.data());
        glBufferSubData(GL_ARRAY_BUFFER, bytes, bytes, mesh.normals.data());
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), reinterpret_cast<const void*>(bytes));
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
        if (indices != mesh.indices) {
            glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                         mesh.indices.data(), GL_STATIC_DRAW);
            indices = mesh.indices;
        }
    }
};

struct Target {
    GLuint fbo = 0, colour = 0, depth = 0;
    int width = 0, height = 0, samples = 0;

    void ensure(int w, int h, int s, bool with_colour) {
        if (fbo && w == width && h == height && s == samples) return;
        release();
        width = w;
        height = h;
        samples = s;
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        auto attach = [&](GLuint& buffer, GLenum format, GLenum point) {
            glGenRenderbuffers(1, &buffer);
            glBindRenderbuffer(GL_RENDERBUFFER, buffer);
            if (s > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, format, w, h);
            else glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, point, GL_RENDERBUFFER, buffer);
        };
        if (with_colour) attach(colour, GL_RGBA8, GL_COLOR_ATTACHMENT0);
        attach(depth, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
        if (!with_colour) {
            glDrawBuffer(GL_NONE);
            glReadBuffer(GL_NONE);
        }
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw Error("renderer: cannot create a " + std::to_string(w) + "x" + std::to_string(h) +
                        " framebuffer with " + std::to_string(s) + " samples");
    }
    void release() {
        if (fbo) glDeleteFramebuffers(1, &fbo);
        if (colour) glDeleteRenderbuffers(1, &colour);
        if (depth) glDeleteRenderbuffers(1, &depth);
        fbo = colour = depth = 0;
    }
};

Instance make_instance(const Eigen::Affine3d& model, const Eigen::Vector3d& axis, const Colour& srgb) {
    Instance in{};
    const Eigen::Matrix4f m = model.matrix().cast<float>();
    std::memcpy(in.model, m.data(), sizeof in.model);
    for (int k = 0; k < 3; ++k) in.axis[k] = static_cast<float>(axis[k]);
    const Colour linear = to_linear(srgb);
    for (int k = 0; k < 3; ++k) in.colour[k] = linear[k];
    return in;
}

// A capsule's frame: +y along a -> b, scaled by its radius, at a.
Eigen::Affine3d capsule_model(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
    const Eigen::Vector3d d = b - a;
    const Eigen::Quaterniond q = d.norm() > 1e-12 ? Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), d)
                                                  : Eigen::Quaterniond::Identity();
    return Eigen::Translation3d(a) * q * Eigen::Scaling(radius);
}

// What one view draws: every shape as an instance, grouped into draws by mesh.
struct Batch {
    const GpuShape* shape;
    int first, count;
};

struct Frame {
    std::vector<Instance> instances;
    std::vector<Batch> batches;
    std::vector<Batch> markers;  // per marker sphere (Scene::spheres order): its one instance
    std::vector<TriangleMesh> tubes;  // the trails
};

}  // namespace

struct Renderer::Impl {
    RenderQuality quality;
    OSMesaContext context = nullptr;
    std::array<unsigned char, 4> dummy{};  // OSMesa wants a buffer; drawing goes to FBOs
    GLint max_size = 0;
    GLuint lit = 0, ground = 0, ground_cubic = 0, depth_only = 0, transparent = 0;
    GLint lit_vp = -1, lit_light_dir = -1, lit_light = -1, lit_eye = -1;
    GLint ground_vp = -1, ground_colour = -1, ground_line = -1, ground_spacing = -1, ground_square = -1;
    GLint cubic_vp = -1, cubic_coefficients = -1, cubic_spacing = -1, cubic_square = -1;
    GLint depth_vp = -1, transparent_vp = -1;
    GLuint instance_buffer = 0;
    std::vector<GpuShape> spheres, capsules;  // per tessellation level
    GpuShape cube, quad;
    std::vector<StreamedMesh> streamed;  // per Scene::meshes entry
    std::vector<StreamedMesh> streamed_tubes;  // per trail tube
    Target multisampled, resolved, counting;
    Target layer_target;  // the layered pass's shapes (only their rectangle is used)
    cv::Mat readback;  // the resolved frame as read, BGRA
    cv::Mat backdrop;  // the layered pass's background and ground, BGR, for backdrop_key
    std::vector<double> backdrop_key;
    cv::Mat layer;     // the layered pass's shapes as read, BGRA premultiplied
    std::vector<GLuint> queries;
    Frame frame;

    void make_current() {
        if (OSMesaGetCurrentContext() == context) return;
        if (!OSMesaMakeCurrent(context, dummy.data(), GL_UNSIGNED_BYTE, 1, 1))
            throw Error("renderer: OSMesaMakeCurrent failed");
    }

    // Lays out the scene's shapes as instances for a camera `scale` times the camera's size,
    // each round one at the tessellation its on-screen size needs, and uploads them.
    void build_frame(const Scene& scene, const Camera& camera, int scale) {
        Frame& f = frame;
        f.instances.clear();
        f.batches.clear();
        f.markers.clear();
        const double focal = std::max(camera.fx, camera.fy) * scale;
        const int levels = static_cast<int>(spheres.size());
        // Radius in pixels of a ball of radius r whose nearest point is at camera depth z; the
        // finest level when it reaches the near plane.
        auto level_for = [&](double r, double z, bool marker) {
            if (!(z - r > camera.near_plane)) return levels - 1;
            const double tolerance = (marker ? quality.marker_outline_px : quality.shape_outline_px) * scale;
            return std::min(levels - 1, detail::tessellation_level(focal * r / (z - r), tolerance, quality.sphere_segments));
        };
        std::vector<std::vector<Instance>> by_level(levels);
        std::vector<std::vector<int>> markers_by_level(levels);  // marker numbers
        int marker_count = 0;
        for (const auto& s : scene.spheres) {
            const int l = level_for(s.radius, camera.depth(s.centre), s.is_marker);
            if (s.is_marker) markers_by_level[l].push_back(marker_count++);
            else markers_by_level[l].push_back(-1);
            by_level[l].push_back(make_instance(Eigen::Translation3d(s.centre) * Eigen::Scaling(s.radius),
                                                Eigen::Vector3d::Zero(), s.colour));
        }
        // Trails: a tube along each stretch of finite points, a ball on each end.
        f.tubes.clear();
        for (const auto& t : scene.trails) {
            std::vector<Eigen::Vector3d> piece;
            auto finish = [&] {
                double nearest = std::numeric_limits<double>::infinity();
                for (const auto& p : piece) nearest = std::min(nearest, camera.depth(p));
                const int l = level_for(t.radius, nearest, false);
                TriangleMesh tube = detail::tube_along(piece, t.radius, detail::kTessellationLevels[static_cast<std::size_t>(l)]);
                if (!tube.indices.empty()) {
                    tube.colour = t.colour;
                    f.tubes.push_back(std::move(tube));
                    for (const Eigen::Vector3d* end : {&piece.front(), &piece.back()}) {
                        by_level[l].push_back(make_instance(Eigen::Translation3d(*end) * Eigen::Scaling(t.radius),
                                                            Eigen::Vector3d::Zero(), t.colour));
                        markers_by_level[l].push_back(-1);
                    }
                }
                piece.clear();
            };
            for (const auto& p : t.points) {
                if (p.allFinite()) piece.push_back(p);
                else finish();
            }
            finish();
        }
        f.markers.resize(marker_count);
        for (int l = 0; l < levels; ++l) {
            if (by_level[l].empty()) continue;
            const int first = static_cast<int>(f.instances.size());
            for (std::size_t i = 0; i < by_level[l].size(); ++i)
                if (markers_by_level[l][i] >= 0) f.markers[markers_by_level[l][i]] = {&spheres[l], first + static_cast<int>(i), 1};
            f.instances.insert(f.instances.end(), by_level[l].begin(), by_level[l].end());
            f.batches.push_back({&spheres[l], first, static_cast<int>(by_level[l].size())});
            by_level[l].clear();
        }
        auto add_capsule = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, const Colour& c) {
            const int l = level_for(r, std::min(camera.depth(a), camera.depth(b)), false);
            by_level[l].push_back(make_instance(capsule_model(a, b, r), b - a, c));
        };
        for (const auto& c : scene.capsules) add_capsule(c.a, c.b, c.radius, c.colour);
        for (int l = 0; l < levels; ++l) {
            if (by_level[l].empty()) continue;
            f.batches.push_back({&capsules[l], static_cast<int>(f.instances.size()), static_cast<int>(by_level[l].size())});
            f.instances.insert(f.instances.end(), by_level[l].begin(), by_level[l].end());
        }
        if (!scene.boxes.empty()) {
            f.batches.push_back({&cube, static_cast<int>(f.instances.size()), static_cast<int>(scene.boxes.size())});
            for (const auto& b : scene.boxes)
                f.instances.push_back(make_instance(b.pose * Eigen::Scaling(b.half_size), Eigen::Vector3d::Zero(), b.colour));
        }
        glBindBuffer(GL_ARRAY_BUFFER, instance_buffer);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(f.instances.size() * sizeof(Instance)),
                     f.instances.data(), GL_STREAM_DRAW);
    }

    // OpenGL's first row is the bottom one: the projection draws upside down instead, so the
    // image reads back top row first (and front faces turn clockwise on screen).
    static Eigen::Matrix4f view_projection(const Camera& camera) {
        const Eigen::Matrix4f flip = Eigen::Vector4f(1, -1, 1, 1).asDiagonal();
        return flip * camera.gl_projection() * camera.gl_view();
    }

    void draw_shapes() {
        glEnable(GL_CULL_FACE);
        for (const auto& b : frame.batches) draw_instances(*b.shape, instance_buffer, b.first, b.count);
    }

    // Scene::meshes may be open or wound either way: drawn without culling, lit on both sides.
    // The trails' tubes are closed by their end balls and wound outwards: culled.
    void draw_meshes(const Scene& scene) {
        draw_triangle_meshes(scene.meshes, streamed, false);
        draw_triangle_meshes(frame.tubes, streamed_tubes, true);
    }

    static void draw_triangle_meshes(const std::vector<TriangleMesh>& meshes, std::vector<StreamedMesh>& buffers, bool cull) {
        if (cull) glEnable(GL_CULL_FACE);
        else glDisable(GL_CULL_FACE);
        if (buffers.size() < meshes.size()) buffers.resize(meshes.size());
        for (std::size_t i = 0; i < meshes.size(); ++i) {
            const TriangleMesh& mesh = meshes[i];
            if (mesh.indices.empty() || mesh.normals.size() != mesh.positions.size()) continue;
            buffers[i].fill(mesh);
            glVertexAttrib1f(2, 0.f);
            set_constant_instance(Eigen::Matrix4f::Identity(), to_linear(mesh.colour));
            glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.indices.size()), GL_UNSIGNED_INT, nullptr);
        }
    }

    static Eigen::Matrix4f ground_model(const Ground& g) {
        const Eigen::Affine3d m = Eigen::Translation3d(g.centre.x(), 0.0, g.centre.z()) *
                                  Eigen::Scaling(g.half_extent, 1.0, g.half_extent);
        return m.matrix().cast<float>();
    }

    void draw_ground_quad(const Ground& g) {
        glDisable(GL_CULL_FACE);
        glBindVertexArray(quad.vao);
        set_constant_instance(ground_model(g), Colour::Zero());
        glDrawElements(GL_TRIANGLES, quad.index_count, GL_UNSIGNED_INT, nullptr);
    }

    // smooth_edge: alpha falls across the square's edge (blend it); else alpha 1 (the edge is
    // left to multisampling).
    void draw_ground(const Scene& scene, const Eigen::Matrix4f& vp, bool smooth_edge = false) {
        if (!scene.ground.visible) return;
        // Lit by the sky ambient and the sun, straight up.
        const Lighting& l = scene.lighting;
        const float k = l.directional * std::max(0.f, static_cast<float>(l.towards_light.normalized().y())) + l.sky_ambient;
        const Colour base = to_linear(scene.ground.colour) * k, line = to_linear(scene.ground.line_colour) * k;
        const auto cubic = ground_srgb_cubic(base, line);
        if (cubic) {
            glUseProgram(ground_cubic);
            glUniformMatrix4fv(cubic_vp, 1, GL_FALSE, vp.data());
            glUniform3fv(cubic_coefficients, 4, (*cubic)[0].data());
            glUniform1f(cubic_spacing, static_cast<float>(scene.ground.spacing));
        } else {
            glUseProgram(ground);
            glUniformMatrix4fv(ground_vp, 1, GL_FALSE, vp.data());
            glUniform3fv(ground_colour, 1, base.data());
            glUniform3fv(ground_line, 1, line.data());
            glUniform1f(ground_spacing, static_cast<float>(scene.ground.spacing));
        }
        const Ground& g = scene.ground;
        const float square[3] = {static_cast<float>(g.centre.x()), static_cast<float>(g.centre.z()),
                                 smooth_edge ? static_cast<float>(g.half_extent) : 1e20f};
        glUniform3fv(cubic ? cubic_square : ground_square, 1, square);
        draw_ground_quad(g);
    }

    void draw_lit(const Scene& scene, const Camera& camera, const Eigen::Matrix4f& vp) {
        glUseProgram(lit);
        glUniformMatrix4fv(lit_vp, 1, GL_FALSE, vp.data());
        const Eigen::Vector3f eye = camera.position().cast<float>();
        glUniform3fv(lit_eye, 1, eye.data());
        const Eigen::Vector3f l = scene.lighting.towards_light.normalized().cast<float>();
        glUniform3fv(lit_light_dir, 1, l.data());
        glUniform4f(lit_light, scene.lighting.directional, scene.lighting.sky_ambient, scene.lighting.ground_ambient,
                    scene.lighting.specular);
        draw_shapes();
        draw_meshes(scene);
    }

    // Issues two occlusion queries per marker against the depth already in the bound
    // framebuffer: its samples that are in front (its own depth passes LEQUAL where nothing
    // hides it), and its whole silhouette (depth test off; with back faces culled a convex
    // shape covers each sample once). Leaves colour and depth writes off.
    void query_markers(const Eigen::Matrix4f& vp) {
        const std::size_t n = frame.markers.size();
        if (queries.size() < 2 * n) {
            const std::size_t old = queries.size();
            queries.resize(2 * n);
            glGenQueries(static_cast<GLsizei>(2 * n - old), queries.data() + old);
        }
        glUseProgram(depth_only);
        glUniformMatrix4fv(depth_vp, 1, GL_FALSE, vp.data());
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        glDepthMask(GL_FALSE);
        glEnable(GL_CULL_FACE);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LEQUAL);
        for (std::size_t k = 0; k < n; ++k) {
            glBeginQuery(GL_SAMPLES_PASSED, queries[2 * k]);
            draw_instances(*frame.markers[k].shape, instance_buffer, frame.markers[k].first, 1);
            glEndQuery(GL_SAMPLES_PASSED);
        }
        glDisable(GL_DEPTH_TEST);
        for (std::size_t k = 0; k < n; ++k) {
            glBeginQuery(GL_SAMPLES_PASSED, queries[2 * k + 1]);
            draw_instances(*frame.markers[k].shape, instance_buffer, frame.markers[k].first, 1);
            glEndQuery(GL_SAMPLES_PASSED);
        }
    }

    // The queries' counts, `per_pixel` samples making one pixel.
    std::vector<MarkerVisibility> query_results(double per_pixel) {
        std::vector<MarkerVisibility> out(frame.markers.size());
        for (std::size_t k = 0; k < out.size(); ++k) {
            GLuint visible = 0, total = 0;
            glGetQueryObjectuiv(queries[2 * k], GL_QUERY_RESULT, &visible);
            glGetQueryObjectuiv(queries[2 * k + 1], GL_QUERY_RESULT, &total);
            out[k] = {visible / per_pixel, total / per_pixel};
        }
        return out;
    }

    // What the layered pass's backdrop depends on: the image and camera, the ground, its light
    // and the background.
    static std::vector<double> backdrop_key_of(const Scene& scene, const Camera& c, int scale) {
        std::vector<double> k{double(c.width), double(c.height), double(scale), c.fx, c.fy, c.cx, c.cy,
                              c.near_plane, c.far_plane};
        const Eigen::Matrix4d m = c.world_to_camera.matrix();
        k.insert(k.end(), m.data(), m.data() + 16);
        const Ground& g = scene.ground;
        k.insert(k.end(), {double(g.visible), g.half_extent, g.centre.x(), g.centre.z(), g.spacing});
        for (const Colour* colour : {&g.colour, &g.line_colour, &scene.background})
            k.insert(k.end(), colour->data(), colour->data() + 3);
        const Lighting& l = scene.lighting;
        k.insert(k.end(), {l.towards_light.x(), l.towards_light.y(), l.towards_light.z(), l.directional, l.sky_ambient});
        return k;
    }

    // Background and ground (blended over it), drawn without multisampling, read back once
    // (read_backdrop) and kept while backdrop_key_of stays the same. Returns whether it was
    // drawn: then read_backdrop must follow.
    bool draw_backdrop(const Scene& scene, const Camera& camera, int scale, const Eigen::Matrix4f& vp) {
        std::vector<double> key = backdrop_key_of(scene, camera, scale);
        if (!backdrop.empty() && key == backdrop_key) return false;
        const int w = camera.width * scale, h = camera.height * scale;
        resolved.ensure(w, h, 1, true);
        glBindFramebuffer(GL_FRAMEBUFFER, resolved.fbo);
        glViewport(0, 0, w, h);
        default_state();
        glClearColor(scene.background.x(), scene.background.y(), scene.background.z(), 1.f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        draw_ground(scene, vp, true);
        glDisable(GL_BLEND);
        backdrop_key = std::move(key);
        return true;
    }

    void read_backdrop() {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, resolved.fbo);
        readback.create(resolved.height, resolved.width, CV_8UC4);
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glReadPixels(0, 0, resolved.width, resolved.height, GL_BGRA, GL_UNSIGNED_BYTE, readback.data);
        cv::cvtColor(readback, backdrop, cv::COLOR_BGRA2BGR);
    }

    // The layered pass (RenderQuality::layered): the kept backdrop, and over it the shapes drawn
    // on a transparent clear inside their screen rectangle only, then the ground as transparent
    // where it is in front of them, in the whole-frame pass's order (the same samples win ties).
    // The shapes are anti-aliased by drawing them at 2 x 2 the size, single-sampled, and
    // averaging: they are many small triangles, and llvmpipe's multisampled rasterizer costs
    // about three times its single-sample one per triangle, at 2 samples as at 4. A backdrop
    // drawn anew is read back only after the shapes are sent: llvmpipe's threads rasterize it
    // while this thread lays out and transforms the shapes.
    cv::Mat render_layered(const Scene& scene, const Camera& camera) {
        const int s = quality.supersample;
        const Eigen::Matrix4f vp = view_projection(camera);
        const bool backdrop_drawn = draw_backdrop(scene, camera, s, vp);
        cv::Mat out;
        const cv::Rect r = detail::shape_screen_rect(scene, camera, s);
        if (!r.empty()) {
            const int k = quality.msaa_samples > 1 ? 2 : 1, ks = k * s;
            const cv::Rect rk(k * r.x, k * r.y, k * r.width, k * r.height);
            build_frame(scene, camera, ks);
            const int w = camera.width * ks, h = camera.height * ks;
            layer_target.ensure(w, h, 1, true);
            glBindFramebuffer(GL_FRAMEBUFFER, layer_target.fbo);
            // A full-size buffer cut to the rectangle by the scissor: the same window
            // coordinates as a whole-frame pass at that size, so the same pixels are covered.
            glViewport(0, 0, w, h);
            default_state();
            glEnable(GL_SCISSOR_TEST);
            glScissor(rk.x, rk.y, rk.width, rk.height);
            glClearColor(0.f, 0.f, 0.f, 0.f);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            draw_lit(scene, camera, vp);
            // Seen from above, the floor can hide only what reaches below it.
            const cv::Rect hidden =
                camera.position().y() > 0 ? detail::shape_screen_rect(scene, camera, ks, 2 * k, 0.0) & rk : rk;
            if (scene.ground.visible && !hidden.empty()) {
                glScissor(hidden.x, hidden.y, hidden.width, hidden.height);
                glUseProgram(transparent);
                glUniformMatrix4fv(transparent_vp, 1, GL_FALSE, vp.data());
                draw_ground_quad(scene.ground);
            }
            glDisable(GL_SCISSOR_TEST);
            if (backdrop_drawn) read_backdrop();
            out = backdrop.clone();
            glBindFramebuffer(GL_READ_FRAMEBUFFER, layer_target.fbo);
            layer.create(rk.height, rk.width, CV_8UC4);
            glPixelStorei(GL_PACK_ALIGNMENT, 4);
            glReadPixels(rk.x, rk.y, rk.width, rk.height, GL_BGRA, GL_UNSIGNED_BYTE, layer.data);
            if (k > 1) cv::resize(layer, layer, r.size(), 0, 0, cv::INTER_AREA);  // 2 x 2 blocks averaged
            cv::Mat under = out(r);
            detail::lay_over(under, layer);
        } else {
            if (backdrop_drawn) read_backdrop();
            out = backdrop.clone();
        }
        default_state();
        if (glGetError() != GL_NO_ERROR) throw Error("renderer: OpenGL error while drawing");
        if (s > 1) cv::resize(out, out, cv::Size(camera.width, camera.height), 0, 0, cv::INTER_AREA);
        return out;
    }

    static void default_state() {
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glFrontFace(GL_CW);  // see view_projection()
        glCullFace(GL_BACK);
    }
};

Renderer::Renderer(const RenderQuality& quality) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.quality = quality;
    if (m.quality.msaa_samples < 1) m.quality.msaa_samples = 1;
    if (m.quality.supersample < 1) m.quality.supersample = 1;
    if (!(m.quality.marker_outline_px > 0)) m.quality.marker_outline_px = RenderQuality{}.marker_outline_px;
    if (!(m.quality.shape_outline_px > 0)) m.quality.shape_outline_px = RenderQuality{}.shape_outline_px;
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                              OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    m.context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!m.context) throw Error("renderer: cannot create an OSMesa OpenGL 3.3 core context");
    m.make_current();
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    m.quality.msaa_samples = std::min(m.quality.msaa_samples, std::max(1, static_cast<int>(max_samples)));
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &m.max_size);

    m.lit = link(kLitFragment);
    m.lit_vp = glGetUniformLocation(m.lit, "view_projection");
    m.lit_light_dir = glGetUniformLocation(m.lit, "towards_light");
    m.lit_light = glGetUniformLocation(m.lit, "light");
    m.lit_eye = glGetUniformLocation(m.lit, "eye");
    m.ground = link(std::string(kGroundLines) + kGroundExact);
    m.ground_vp = glGetUniformLocation(m.ground, "view_projection");
    m.ground_colour = glGetUniformLocation(m.ground, "ground_lit");
    m.ground_line = glGetUniformLocation(m.ground, "line_lit");
    m.ground_spacing = glGetUniformLocation(m.ground, "grid_spacing");
    m.ground_square = glGetUniformLocation(m.ground, "ground_square");
    m.ground_cubic = link(std::string(kGroundLines) + kGroundCubic);
    m.cubic_vp = glGetUniformLocation(m.ground_cubic, "view_projection");
    m.cubic_coefficients = glGetUniformLocation(m.ground_cubic, "srgb_cubic");
    m.cubic_spacing = glGetUniformLocation(m.ground_cubic, "grid_spacing");
    m.cubic_square = glGetUniformLocation(m.ground_cubic, "ground_square");
    m.depth_only = link(kDepthFragment);
    m.depth_vp = glGetUniformLocation(m.depth_only, "view_projection");
    m.transparent = link(kTransparentFragment);
    m.transparent_vp = glGetUniformLocation(m.transparent, "view_projection");

    glGenBuffers(1, &m.instance_buffer);
    for (int segments : detail::kTessellationLevels) {
        if (!m.spheres.empty() && segments > m.quality.sphere_segments) break;
        m.spheres.push_back(upload(detail::unit_sphere(segments), m.instance_buffer));
        m.capsules.push_back(upload(detail::unit_capsule(segments), m.instance_buffer));
    }
    m.cube = upload(detail::unit_cube(), m.instance_buffer);
    m.quad = upload(detail::unit_quad(), m.instance_buffer);
    // The quad is drawn alone, with constant instance attributes.
    glBindVertexArray(m.quad.vao);
    for (GLuint a = kFirstInstanceAttribute; a < kFirstInstanceAttribute + kInstanceAttributes; ++a)
        glDisableVertexAttribArray(a);
    glBindVertexArray(0);
}

Renderer::~Renderer() {
    if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

const RenderQuality& Renderer::quality() const { return impl_->quality; }

cv::Mat Renderer::render(const Scene& scene, const Camera& camera) { return render(scene, camera, nullptr); }

cv::Mat Renderer::render(const Scene& scene, const Camera& camera, std::vector<MarkerVisibility>* visibility) {
    if (camera.width <= 0 || camera.height <= 0) throw Error("renderer: image size must be positive");
    Impl& m = *impl_;
    m.make_current();
    const int s = m.quality.supersample;
    const int w = camera.width * s, h = camera.height * s;
    if (w > m.max_size || h > m.max_size)
        throw Error("renderer: " + std::to_string(w) + "x" + std::to_string(h) +
                    " is larger than OpenGL allows (" + std::to_string(m.max_size) + ")");
    if (m.quality.layered && !visibility) return m.render_layered(scene, camera);
    const bool msaa = m.quality.msaa_samples > 1;
    m.resolved.ensure(w, h, 1, true);
    if (msaa) m.multisampled.ensure(w, h, m.quality.msaa_samples, true);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa ? m.multisampled.fbo : m.resolved.fbo);
    glViewport(0, 0, w, h);
    Impl::default_state();
    glClearColor(scene.background.x(), scene.background.y(), scene.background.z(), 1.f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    m.build_frame(scene, camera, s);
    const Eigen::Matrix4f vp = Impl::view_projection(camera);
    m.draw_lit(scene, camera, vp);
    m.draw_ground(scene, vp);  // last: the depth test skips shading it behind everything else
    if (visibility) m.query_markers(vp);
    if (msaa) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, m.multisampled.fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolved.fbo);
        glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolved.fbo);
    // Read as BGRA, the framebuffer's own layout (a copy in Mesa; three-byte BGR goes through
    // its generic per-pixel packing, slower than the drawing), then drop alpha.
    m.readback.create(h, w, CV_8UC4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, w, h, GL_BGRA, GL_UNSIGNED_BYTE, m.readback.data);
    cv::Mat bgr;
    cv::cvtColor(m.readback, bgr, cv::COLOR_BGRA2BGR);
    if (visibility) *visibility = m.query_results(static_cast<double>(m.quality.msaa_samples) * s * s);
    Impl::default_state();
    if (glGetError() != GL_NO_ERROR) throw Error("renderer: OpenGL error while drawing");
    if (s > 1) cv::resize(bgr, bgr, cv::Size(camera.width, camera.height), 0, 0, cv::INTER_AREA);
    return bgr;
}

std::vector<MarkerVisibility> Renderer::marker_visibility(const Scene& scene, const Camera& camera) {
    if (camera.width <= 0 || camera.height <= 0) throw Error("renderer: image size must be positive");
    Impl& m = *impl_;
    m.make_current();
    m.counting.ensure(camera.width, camera.height, 1, false);
    glBindFramebuffer(GL_FRAMEBUFFER, m.counting.fbo);
    glViewport(0, 0, camera.width, camera.height);
    Impl::default_state();
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glClear(GL_DEPTH_BUFFER_BIT);
    m.build_frame(scene, camera, 1);
    const Eigen::Matrix4f vp = Impl::view_projection(camera);
    glUseProgram(m.depth_only);
    glUniformMatrix4fv(m.depth_vp, 1, GL_FALSE, vp.data());
    if (scene.ground.visible) m.draw_ground_quad(scene.ground);
    m.draw_shapes();
    m.draw_meshes(scene);
    m.query_markers(vp);
    std::vector<MarkerVisibility> out = m.query_results(1.0);
    Impl::default_state();
    if (glGetError() != GL_NO_ERROR) throw Error("renderer: OpenGL error while counting marker pixels");
    return out;
}

}  // namespace huecap::render
