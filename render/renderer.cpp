#include "huecap/render/renderer.hpp"

#include <GL/osmesa.h>
#include <GL/glcorearb.h>

#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "huecap/error.hpp"

namespace huecap::render {

namespace {

const char* const kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 model;
uniform mat3 normal_matrix;
uniform mat4 view_projection;
out vec3 world_normal;
out vec3 world_position;
void main() {
    vec4 w = model * vec4(position, 1.0);
    world_position = w.xyz;
    world_normal = normal_matrix * normal;
    gl_Position = view_projection * w;
}
)";

// Lighting in linear light, output sRGB-encoded. mode 0: lit mesh, 1: flat colour,
// 2: ground plane with an anti-aliased grid.
const char* const kMeshFragment = R"(#version 330 core
in vec3 world_normal;
in vec3 world_position;
uniform vec3 colour;
uniform vec3 line_colour;
uniform float grid_spacing;
uniform int mode;
uniform vec3 towards_light;
uniform vec4 light;  // directional, sky ambient, ground ambient, specular
uniform vec3 eye;
out vec4 fragment;
vec3 to_linear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}
vec3 to_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
void main() {
    if (mode == 1) { fragment = vec4(colour, 1.0); return; }
    vec3 albedo = to_linear(colour);
    vec3 n = normalize(world_normal);
    if (mode == 2) {
        n = vec3(0.0, 1.0, 0.0);
        vec2 g = world_position.xz / grid_spacing;
        vec2 d = abs(fract(g - 0.5) - 0.5) / max(fwidth(g), vec2(1e-6));
        float on_line = 1.0 - min(min(d.x, d.y), 1.0);
        // Lines closer than about two pixels would alias into moire: fade them out.
        on_line *= clamp(1.6 - 2.0 * max(fwidth(g).x, fwidth(g).y), 0.0, 1.0);
        albedo = mix(albedo, to_linear(line_colour), on_line);
    } else if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 l = normalize(towards_light);
    vec3 v = normalize(eye - world_position);
    float diffuse = light.x * max(dot(n, l), 0.0);
    float ambient = mix(light.z, light.y, 0.5 + 0.5 * n.y);
    float spec = mode == 2 ? 0.0 : light.w * pow(max(dot(n, normalize(l + v)), 0.0), 40.0);
    fragment = vec4(to_srgb(albedo * (diffuse + ambient) + vec3(spec)), 1.0);
}
)";

GLuint compile(GLenum type, const char* source) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &source, nullptr);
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

struct Mesh {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei index_count = 0;
};

struct Vertex {
    float p[3];
    float n[3];
};

Mesh upload(const std::vector<Vertex>& vertices, const std::vector<unsigned>& indices) {
    Mesh m;
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    glGenBuffers(1, &m.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                 vertices.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &m.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)),
                 indices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offsetof(Vertex, n)));
    glBindVertexArray(0);
    m.index_count = static_cast<GLsizei>(indices.size());
    return m;
}

// Re-fills a mesh's buffers in place (meshes that change every frame).
void refill(Mesh& m, const std::vector<Vertex>& vertices, const std::vector<unsigned>& indices) {
    if (!m.vao) {
        m = upload(vertices, indices);
        return;
    }
    glBindVertexArray(m.vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                 vertices.data(), GL_STREAM_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)),
                 indices.data(), GL_STREAM_DRAW);
    glBindVertexArray(0);
    m.index_count = static_cast<GLsizei>(indices.size());
}

// Unit sphere, `segments` around and segments / 2 from pole to pole.
Mesh make_sphere(int segments) {
    const int rings = std::max(segments / 2, 4);
    std::vector<Vertex> v;
    std::vector<unsigned> idx;
    for (int r = 0; r <= rings; ++r) {
        const double theta = M_PI * r / rings;
        for (int s = 0; s <= segments; ++s) {
            const double phi = 2 * M_PI * s / segments;
            const float x = static_cast<float>(std::sin(theta) * std::cos(phi));
            const float y = static_cast<float>(std::cos(theta));
            const float z = static_cast<float>(std::sin(theta) * std::sin(phi));
            v.push_back({{x, y, z}, {x, y, z}});
        }
    }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            const unsigned a = r * (segments + 1) + s, b = a + segments + 1;
            idx.insert(idx.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    return upload(v, idx);
}

// Open cylinder of radius 1 from y = 0 to y = 1.
Mesh make_cylinder(int segments) {
    std::vector<Vertex> v;
    std::vector<unsigned> idx;
    for (int s = 0; s <= segments; ++s) {
        const double phi = 2 * M_PI * s / segments;
        const float x = static_cast<float>(std::cos(phi)), z = static_cast<float>(std::sin(phi));
        v.push_back({{x, 0, z}, {x, 0, z}});
        v.push_back({{x, 1, z}, {x, 0, z}});
    }
    for (int s = 0; s < segments; ++s) {
        const unsigned a = 2 * s;
        idx.insert(idx.end(), {a, a + 1, a + 2, a + 2, a + 1, a + 3});
    }
    return upload(v, idx);
}

// Cube from -1 to 1 with face normals.
Mesh make_cube() {
    std::vector<Vertex> v;
    std::vector<unsigned> idx;
    for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            const unsigned base = static_cast<unsigned>(v.size());
            for (int k = 0; k < 4; ++k) {
                Vertex vert{};
                vert.p[axis] = static_cast<float>(sign);
                vert.p[u] = (k & 1) ? 1.f : -1.f;
                vert.p[w] = (k & 2) ? 1.f : -1.f;
                vert.n[axis] = static_cast<float>(sign);
                v.push_back(vert);
            }
            idx.insert(idx.end(), {base, base + 1, base + 2, base + 2, base + 1, base + 3});
        }
    return upload(v, idx);
}

// Square in the y = 0 plane from -1 to 1.
Mesh make_quad() {
    std::vector<Vertex> v{{{-1, 0, -1}, {0, 1, 0}}, {{1, 0, -1}, {0, 1, 0}},
                          {{-1, 0, 1}, {0, 1, 0}}, {{1, 0, 1}, {0, 1, 0}}};
    return upload(v, {0, 1, 2, 2, 1, 3});
}

struct Target {
    GLuint fbo = 0, colour = 0, depth = 0;
    int width = 0, height = 0, samples = 0;

    void ensure(int w, int h, int s) {
        if (fbo && w == width && h == height && s == samples) return;
        release();
        width = w;
        height = h;
        samples = s;
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenRenderbuffers(1, &colour);
        glBindRenderbuffer(GL_RENDERBUFFER, colour);
        if (s > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, w, h);
        else glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
        glGenRenderbuffers(1, &depth);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        if (s > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, w, h);
        else glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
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

Eigen::Matrix4f sphere_model(const Eigen::Vector3d& centre, double radius) {
    Eigen::Affine3d m = Eigen::Translation3d(centre) * Eigen::Scaling(radius);
    return m.matrix().cast<float>();
}

Eigen::Matrix4f cylinder_model(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
    const Eigen::Vector3d d = b - a;
    const double length = d.norm();
    const Eigen::Quaterniond q = length > 1e-12
                                     ? Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), d)
                                     : Eigen::Quaterniond::Identity();
    Eigen::Affine3d m = Eigen::Translation3d(a) * q * Eigen::Scaling(radius, length, radius);
    return m.matrix().cast<float>();
}

}  // namespace

struct Renderer::Impl {
    RenderQuality quality;
    OSMesaContext context = nullptr;
    std::array<unsigned char, 4> dummy{};  // OSMesa wants a buffer; drawing goes to FBOs
    GLuint program = 0;
    GLint u_model = -1, u_normal = -1, u_vp = -1, u_colour = -1, u_line = -1, u_spacing = -1,
          u_mode = -1, u_light_dir = -1, u_light = -1, u_eye = -1;
    Mesh sphere, cap, cylinder, cube, quad;  // cap: a coarse sphere for capsule ends and trails
    Mesh streamed;                           // Scene::meshes, re-filled per mesh
    Target multisampled, resolved, counting;
    GLuint query = 0;

    void make_current() {
        if (!OSMesaMakeCurrent(context, dummy.data(), GL_UNSIGNED_BYTE, 1, 1))
            throw Error("renderer: OSMesaMakeCurrent failed");
    }

    void draw(const Mesh& mesh, const Eigen::Matrix4f& model, const Colour& colour) {
        const Eigen::Matrix3f normal = model.topLeftCorner<3, 3>().inverse().transpose();
        glUniformMatrix4fv(u_model, 1, GL_FALSE, model.data());
        glUniformMatrix3fv(u_normal, 1, GL_FALSE, normal.data());
        glUniform3fv(u_colour, 1, colour.data());
        glBindVertexArray(mesh.vao);
        glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
    }

    void draw_capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, const Colour& c) {
        draw(cylinder, cylinder_model(a, b, r), c);
        draw(cap, sphere_model(a, r), c);
        draw(cap, sphere_model(b, r), c);
    }

    void set_camera(const Scene& scene, const Camera& camera) {
        glUseProgram(program);
        const Eigen::Matrix4f vp = camera.gl_projection() * camera.gl_view();
        glUniformMatrix4fv(u_vp, 1, GL_FALSE, vp.data());
        const Eigen::Vector3f eye = camera.position().cast<float>();
        glUniform3fv(u_eye, 1, eye.data());
        const Eigen::Vector3f l = scene.lighting.towards_light.normalized().cast<float>();
        glUniform3fv(u_light_dir, 1, l.data());
        glUniform4f(u_light, scene.lighting.directional, scene.lighting.sky_ambient,
                    scene.lighting.ground_ambient, scene.lighting.specular);
    }

    // Everything but the ground. flat: plain colours (visibility passes).
    void draw_objects(const Scene& scene, bool flat) {
        glUniform1i(u_mode, flat ? 1 : 0);
        for (const auto& c : scene.capsules) draw_capsule(c.a, c.b, c.radius, c.colour);
        for (const auto& b : scene.boxes) {
            Eigen::Affine3d m = b.pose * Eigen::Scaling(b.half_size);
            draw(cube, m.matrix().cast<float>(), b.colour);
        }
        for (const auto& s : scene.spheres) draw(sphere, sphere_model(s.centre, s.radius), s.colour);
        for (const auto& t : scene.trails)
            for (std::size_t i = 0; i + 1 < t.points.size(); ++i)
                if (t.points[i].allFinite() && t.points[i + 1].allFinite()) {
                    draw(cylinder, cylinder_model(t.points[i], t.points[i + 1], t.radius), t.colour);
                    draw(cap, sphere_model(t.points[i + 1], t.radius), t.colour);
                }
        for (const auto& mesh : scene.meshes) draw_triangles(mesh);
    }

    void draw_triangles(const TriangleMesh& mesh) {
        if (mesh.indices.empty() || mesh.normals.size() != mesh.positions.size()) return;
        std::vector<Vertex> vertices(mesh.positions.size());
        for (std::size_t i = 0; i < vertices.size(); ++i)
            for (int k = 0; k < 3; ++k) {
                vertices[i].p[k] = mesh.positions[i][k];
                vertices[i].n[k] = mesh.normals[i][k];
            }
        refill(streamed, vertices, mesh.indices);
        draw(streamed, Eigen::Matrix4f::Identity(), mesh.colour);
    }

    void draw_ground(const Scene& scene) {
        if (!scene.ground.visible) return;
        glUniform1i(u_mode, 2);
        glUniform3fv(u_line, 1, scene.ground.line_colour.data());
        glUniform1f(u_spacing, static_cast<float>(scene.ground.spacing));
        Eigen::Affine3d m = Eigen::Translation3d(scene.ground.centre.x(), 0.0, scene.ground.centre.z()) *
                            Eigen::Scaling(scene.ground.half_extent, 1.0, scene.ground.half_extent);
        draw(quad, m.matrix().cast<float>(), scene.ground.colour);
    }
};

Renderer::Renderer(const RenderQuality& quality) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.quality = quality;
    if (m.quality.msaa_samples < 1) m.quality.msaa_samples = 1;
    if (m.quality.supersample < 1) m.quality.supersample = 1;
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                              OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    m.context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!m.context) throw Error("renderer: cannot create an OSMesa OpenGL 3.3 core context");
    m.make_current();
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    m.quality.msaa_samples = std::min(m.quality.msaa_samples, std::max(1, static_cast<int>(max_samples)));

    const GLuint vs = compile(GL_VERTEX_SHADER, kMeshVertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, kMeshFragment);
    m.program = glCreateProgram();
    glAttachShader(m.program, vs);
    glAttachShader(m.program, fs);
    glLinkProgram(m.program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(m.program, GL_LINK_STATUS, &ok);
    if (!ok) throw Error("renderer: shader program does not link");
    m.u_model = glGetUniformLocation(m.program, "model");
    m.u_normal = glGetUniformLocation(m.program, "normal_matrix");
    m.u_vp = glGetUniformLocation(m.program, "view_projection");
    m.u_colour = glGetUniformLocation(m.program, "colour");
    m.u_line = glGetUniformLocation(m.program, "line_colour");
    m.u_spacing = glGetUniformLocation(m.program, "grid_spacing");
    m.u_mode = glGetUniformLocation(m.program, "mode");
    m.u_light_dir = glGetUniformLocation(m.program, "towards_light");
    m.u_light = glGetUniformLocation(m.program, "light");
    m.u_eye = glGetUniformLocation(m.program, "eye");

    m.sphere = make_sphere(std::max(8, m.quality.sphere_segments));
    m.cap = make_sphere(16);
    m.cylinder = make_cylinder(16);
    m.cube = make_cube();
    m.quad = make_quad();
    glGenQueries(1, &m.query);
}

Renderer::~Renderer() {
    if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

const RenderQuality& Renderer::quality() const { return impl_->quality; }

cv::Mat Renderer::render(const Scene& scene, const Camera& camera) {
    if (camera.width <= 0 || camera.height <= 0) throw Error("renderer: image size must be positive");
    Impl& m = *impl_;
    m.make_current();
    const int s = m.quality.supersample;
    const int w = camera.width * s, h = camera.height * s;
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (w > max_size || h > max_size)
        throw Error("renderer: " + std::to_string(w) + "x" + std::to_string(h) +
                    " is larger than OpenGL allows (" + std::to_string(max_size) + ")");
    const bool msaa = m.quality.msaa_samples > 1;
    m.resolved.ensure(w, h, 1);
    if (msaa) m.multisampled.ensure(w, h, m.quality.msaa_samples);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa ? m.multisampled.fbo : m.resolved.fbo);
    glViewport(0, 0, w, h);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDisable(GL_CULL_FACE);
    if (msaa) glEnable(GL_MULTISAMPLE);
    glClearColor(scene.background.x(), scene.background.y(), scene.background.z(), 1.f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    m.set_camera(scene, camera);
    m.draw_ground(scene);
    m.draw_objects(scene, false);
    if (msaa) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, m.multisampled.fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolved.fbo);
        glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolved.fbo);
    cv::Mat rgba(h, w, CV_8UC4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
    if (glGetError() != GL_NO_ERROR) throw Error("renderer: OpenGL error while drawing");
    cv::Mat bgr;
    cv::flip(rgba, rgba, 0);  // OpenGL's first row is the bottom one
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
    if (s > 1) cv::resize(bgr, bgr, cv::Size(camera.width, camera.height), 0, 0, cv::INTER_AREA);
    return bgr;
}

std::vector<MarkerVisibility> Renderer::marker_visibility(const Scene& scene, const Camera& camera) {
    Impl& m = *impl_;
    m.make_current();
    m.counting.ensure(camera.width, camera.height, 1);
    glBindFramebuffer(GL_FRAMEBUFFER, m.counting.fbo);
    glViewport(0, 0, camera.width, camera.height);
    glDisable(GL_MULTISAMPLE);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glClear(GL_DEPTH_BUFFER_BIT);
    m.set_camera(scene, camera);
    m.draw_ground(scene);
    m.draw_objects(scene, true);

    std::vector<MarkerVisibility> out;
    auto count = [&](const Sphere& s) {
        glBeginQuery(GL_SAMPLES_PASSED, m.query);
        m.draw(m.sphere, sphere_model(s.centre, s.radius), s.colour);
        glEndQuery(GL_SAMPLES_PASSED);
        GLuint n = 0;
        glGetQueryObjectuiv(m.query, GL_QUERY_RESULT, &n);
        return static_cast<double>(n);
    };
    // Same geometry and program as the depth pass, so a sphere's own front fragments pass
    // LEQUAL exactly where nothing else is in front of it.
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_LEQUAL);
    for (const auto& s : scene.spheres)
        if (s.is_marker) out.push_back({count(s), 0.0});
    // Whole silhouettes: each sphere alone against a cleared depth buffer.
    std::size_t k = 0;
    for (const auto& s : scene.spheres) {
        if (!s.is_marker) continue;
        glDepthMask(GL_TRUE);
        glClear(GL_DEPTH_BUFFER_BIT);
        glDepthFunc(GL_LESS);
        m.draw(m.sphere, sphere_model(s.centre, s.radius), s.colour);
        glDepthMask(GL_FALSE);
        glDepthFunc(GL_LEQUAL);
        out[k++].total_pixels = count(s);
    }
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    return out;
}

}  // namespace huecap::render
