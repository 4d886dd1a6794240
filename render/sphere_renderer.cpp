#include "sphere_renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <string>

#include "gl_context.hpp"

namespace booming::render {

namespace {

const char* kSphereVertex = R"(#version 450 core
layout(location = 0) in vec4 sphere;  // centre, radius (per instance)
layout(location = 1) in vec4 colour;  // (per instance)
uniform mat4 view;
uniform mat4 proj;
out vec3 vCentre;
out float vRadius;
out vec3 vColour;
out vec3 vPoint;
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1) * 2.0 - 1.0, float(gl_VertexID >> 1) * 2.0 - 1.0);
  vec3 c = (view * vec4(sphere.xyz, 1.0)).xyz;
  float r = sphere.w;
  // A quad through the centre, normal to the line of sight, as large as the sphere's perspective outline.
  vec3 w = normalize(c);
  vec3 u = normalize(cross(w, abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
  vec3 v = cross(u, w);
  float l2 = dot(c, c);
  float s = 1.02 * r * sqrt(l2 / max(l2 - r * r, 1e-6));
  vec3 p = c + (corner.x * u + corner.y * v) * s;
  vCentre = c;
  vRadius = r;
  vColour = colour.rgb;
  vPoint = p;
  gl_Position = proj * vec4(p, 1.0);
  // One depth for the whole sphere: its tangent length sqrt(|c|^2 - r^2) from the eye, taken as a distance along the
  // axis (window depth -proj[2][2] + proj[3][2] / t). Disjoint spheres ordered by it occlude each other as their
  // surfaces would (the power of the eye orders them: exact for unequal radii too). Grains in contact overlap by
  // 1e-4 to 1e-3 d (1.6e-2 in the soft layers): only a sliver that wide can differ from the surfaces' own order,
  // below a pixel at a video's scale. The fragment shader writes no depth, so the rasteriser tests depth before shading
  // and drops the fragments of the spheres drawn behind (they are drawn nearest first).
  float t = sqrt(max(l2 - r * r, 1e-12));
  gl_Position.z = (-proj[2][2] + proj[3][2] / t) * gl_Position.w;
}
)";

const char* kSphereFragment = R"(#version 450 core
in vec3 vCentre;
in float vRadius;
in vec3 vColour;
in vec3 vPoint;
uniform float outline;
out vec4 fragColour;
void main() {
  vec3 d = normalize(vPoint);
  float b = dot(d, vCentre);
  float disc = b * b - (dot(vCentre, vCentre) - vRadius * vRadius);
  if (disc < 0.0) discard;
  vec3 hit = d * (b - sqrt(disc));
  vec3 n = (hit - vCentre) / vRadius;
  const vec3 light = vec3(0.3498, 0.5997, 0.7197);  // normalize(0.35, 0.6, 0.72)
  float facing = max(dot(n, -d), 0.0);
  float diffuse = max(dot(n, light), 0.0);
  // Specular power 48 by squaring (x^32 x^16), cheaper than pow's exp2(log2) on llvmpipe.
  float s1 = max(dot(n, normalize(light - d)), 0.0);
  float s2 = s1 * s1, s4 = s2 * s2, s8 = s4 * s4, s16 = s8 * s8;
  float specular = s16 * s16 * s16;
  float rim = 0.5 + 0.5 * facing;  // darker towards the outline: touching spheres stay apart
  vec3 c = vColour * (0.42 + 0.58 * diffuse) * rim + 0.12 * specular;
  if (facing < outline) c *= 0.3;
  fragColour = vec4(c, 1.0);
}
)";

const char* kLineVertex = R"(#version 450 core
layout(location = 0) in vec3 position;
uniform mat4 view;
uniform mat4 proj;
out vec3 vPoint;
void main() {
  vPoint = (view * vec4(position, 1.0)).xyz;
  gl_Position = proj * vec4(vPoint, 1.0);
}
)";

// The lines' depth on the spheres' scale: a point's distance from the eye taken along the axis.
const char* kLineFragment = R"(#version 450 core
in vec3 vPoint;
uniform mat4 proj;
uniform vec3 colour;
out vec4 fragColour;
void main() {
  gl_FragDepth = 0.5 * (-proj[2][2] + proj[3][2] / length(vPoint)) + 0.5;
  fragColour = vec4(colour, 1.0);
}
)";

GLuint compile(GLenum type, const char* source, const char* name) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw RenderError(std::string("OpenGL: compiling the ") + name + " shader failed: " + log);
  }
  return shader;
}

GLuint link(const char* vertex, const char* fragment, const char* name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex, name);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, name);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw RenderError(std::string("OpenGL: linking the ") + name + " program failed: " + log);
  }
  return program;
}

}  // namespace

SphereRenderer::SphereRenderer() {
  m_sphereProgram = link(kSphereVertex, kSphereFragment, "sphere");
  m_lineProgram = link(kLineVertex, kLineFragment, "line");
  glGenVertexArrays(1, &m_vao);
  glBindVertexArray(m_vao);
  glGenBuffers(1, &m_sphereBuffer);
  glBindBuffer(GL_ARRAY_BUFFER, m_sphereBuffer);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  glVertexAttribDivisor(0, 1);
  glGenBuffers(1, &m_colourBuffer);
  glBindBuffer(GL_ARRAY_BUFFER, m_colourBuffer);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, 0, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribDivisor(1, 1);
  glGenVertexArrays(1, &m_lineVao);
  glBindVertexArray(m_lineVao);
  glGenBuffers(1, &m_lineBuffer);
  glBindBuffer(GL_ARRAY_BUFFER, m_lineBuffer);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  glBindVertexArray(0);
  checkGl("setting up the sphere renderer");
}

SphereRenderer::~SphereRenderer() {
  glDeleteBuffers(1, &m_sphereBuffer);
  glDeleteBuffers(1, &m_colourBuffer);
  glDeleteBuffers(1, &m_lineBuffer);
  glDeleteVertexArrays(1, &m_vao);
  glDeleteVertexArrays(1, &m_lineVao);
  glDeleteProgram(m_sphereProgram);
  glDeleteProgram(m_lineProgram);
}

void SphereRenderer::render(const SphereBatch& spheres, const Camera& camera, int width, int height,
                            const RenderStyle& style, float lx, float ly, float cellHeight, int viewportX) {
  glViewport(viewportX, 0, width, height);
  glClearColor(style.background[0], style.background[1], style.background[2], 1.0f);
  glClearDepth(1.0);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const Eigen::Matrix4f view = camera.view();
  const Eigen::Matrix4f proj = camera.projection(aspect);

  const SphereBatch* drawn = &spheres;
  if (style.cull && spheres.size() > 0) {
    // The kept spheres nearest first: the early depth test then skips the shading of what they hide.
    m_culler.cull(spheres, view, proj, width, height, m_visible);
    m_culler.keptNearestFirst(m_visible, m_keptOrder);
    m_kept.xyzr.clear();
    m_kept.rgba.clear();
    for (const std::uint32_t i : m_keptOrder) {
      m_kept.xyzr.insert(m_kept.xyzr.end(), spheres.xyzr.begin() + 4 * i, spheres.xyzr.begin() + 4 * i + 4);
      m_kept.rgba.insert(m_kept.rgba.end(), spheres.rgba.begin() + 4 * i, spheres.rgba.begin() + 4 * i + 4);
    }
    drawn = &m_kept;
  }
  m_drawn = drawn->size();
  if (drawn->size() > 0) {
    glUseProgram(m_sphereProgram);
    glUniformMatrix4fv(glGetUniformLocation(m_sphereProgram, "view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(glGetUniformLocation(m_sphereProgram, "proj"), 1, GL_FALSE, proj.data());
    glUniform1f(glGetUniformLocation(m_sphereProgram, "outline"), style.outline);
    glBindVertexArray(m_vao);
    glBindBuffer(GL_ARRAY_BUFFER, m_sphereBuffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(drawn->xyzr.size() * sizeof(float)), drawn->xyzr.data(),
                 GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, m_colourBuffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(drawn->rgba.size()), drawn->rgba.data(), GL_STREAM_DRAW);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(drawn->size()));
  }
  if (style.cellEdges && lx > 0.0f) {
    const float e[] = {0, 0, 0, lx, 0, 0, lx, 0, 0, lx, ly, 0, lx, ly, 0, 0, ly, 0, 0, ly, 0, 0, 0, 0,
                       0, 0, cellHeight, lx, 0, cellHeight, lx, 0, cellHeight, lx, ly, cellHeight,
                       lx, ly, cellHeight, 0, ly, cellHeight, 0, ly, cellHeight, 0, 0, cellHeight,
                       0, 0, 0, 0, 0, cellHeight, lx, 0, 0, lx, 0, cellHeight,
                       lx, ly, 0, lx, ly, cellHeight, 0, ly, 0, 0, ly, cellHeight};
    glUseProgram(m_lineProgram);
    glUniformMatrix4fv(glGetUniformLocation(m_lineProgram, "view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(glGetUniformLocation(m_lineProgram, "proj"), 1, GL_FALSE, proj.data());
    glUniform3fv(glGetUniformLocation(m_lineProgram, "colour"), 1, style.edgeColour.data());
    glBindVertexArray(m_lineVao);
    glBindBuffer(GL_ARRAY_BUFFER, m_lineBuffer);
    glBufferData(GL_ARRAY_BUFFER, sizeof e, e, GL_STREAM_DRAW);
    glDrawArrays(GL_LINES, 0, 24);
  }
  glBindVertexArray(0);
  checkGl("drawing the spheres");
}

}  // namespace booming::render
