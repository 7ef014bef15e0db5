#include "reports/render.h"

#include <GL/gl.h>
#include <GL/glu.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "common/part_types.h"
#include "reports/colours.h"

namespace feasiflow::reports {

namespace {

void set_colour(const Colour& c, float alpha = 1.0f) { glColor4f(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, alpha); }

void draw_mesh(const geometry::TriangleMesh& mesh) {
  glBegin(GL_TRIANGLES);
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    const Eigen::Vector3d a = mesh.vertices_mm.row(mesh.faces(f, 0)), b = mesh.vertices_mm.row(mesh.faces(f, 1)),
                          c = mesh.vertices_mm.row(mesh.faces(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    glNormal3d(n.x(), n.y(), n.z());
    glVertex3d(a.x(), a.y(), a.z());
    glVertex3d(b.x(), b.y(), b.z());
    glVertex3d(c.x(), c.y(), c.z());
  }
  glEnd();
}

// The calling thread's OSMesa context, made once and kept: llvmpipe compiles its shaders per
// context, and compiling them for every image cost more than drawing it.
OSMesaContext thread_context() {
  struct Holder {
    OSMesaContext context = nullptr;
    ~Holder() {
      if (context) OSMesaDestroyContext(context);
    }
  };
  thread_local Holder holder;
  if (!holder.context) holder.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!holder.context) throw std::runtime_error("render: cannot create an OSMesa context");
  return holder.context;
}

}  // namespace

std::vector<Colour> colours_for_values(const std::vector<double>& values) {
  double lo = 0.0, hi = 0.0;
  for (double v : values) lo = std::min(lo, v), hi = std::max(hi, v);
  std::vector<Colour> out;
  const double span = std::max(std::abs(lo), std::abs(hi));
  for (double v : values) out.push_back(lo >= 0.0 ? viridis(hi > 0 ? v / hi : 0.0) : diverging(span > 0 ? v / span : 0.0));
  return out;
}

Image render_assembly(const geometry::AssemblyGeometry& geometry, const RenderOptions& options) {
  const int w = options.width, h = options.height;
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4);
  if (!OSMesaMakeCurrent(thread_context(), rgba.data(), GL_UNSIGNED_BYTE, w, h)) {
    throw std::runtime_error("render: cannot bind the OSMesa buffer");
  }
  // Scene bounds.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : geometry.parts) {
    if (p.world_mesh.vertices_mm.rows() == 0) continue;
    lo = lo.cwiseMin(p.world_mesh.vertices_mm.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(p.world_mesh.vertices_mm.colwise().maxCoeff().transpose());
  }
  if (lo.x() > hi.x()) lo.setZero(), hi.setOnes();
  const Eigen::Vector3d centre = (lo + hi) / 2.0;
  const double radius = std::max(1.0, (hi - lo).norm() / 2.0);
  const double aspect = static_cast<double>(w) / h;

  // The context is reused: every state this drawing relies on is set here.
  glViewport(0, 0, w, h);
  glDisable(GL_BLEND);
  glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  if (options.view == RenderOptions::View::top) {
    glMatrixMode(GL_PROJECTION);
    const double half = radius * 1.15;
    glOrtho(-half * aspect, half * aspect, -half, half, -10 * radius, 10 * radius);
    glMatrixMode(GL_MODELVIEW);
    gluLookAt(centre.x(), centre.y(), centre.z() + 3 * radius, centre.x(), centre.y(), centre.z(), 0, 1, 0);
  } else {
    glMatrixMode(GL_PROJECTION);
    gluPerspective(30.0, aspect, radius * 0.1, radius * 20);
    glMatrixMode(GL_MODELVIEW);
    const Eigen::Vector3d eye = centre + Eigen::Vector3d(1.0, -1.3, 1.1).normalized() * radius * 4.0;
    gluLookAt(eye.x(), eye.y(), eye.z(), centre.x(), centre.y(), centre.z(), 0, 0, 1);
  }
  // A headlight from over the viewer's shoulder, plus ambient light.
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_NORMALIZE);
  const GLfloat ambient[] = {0.35f, 0.35f, 0.35f, 1.0f}, diffuse[] = {0.75f, 0.75f, 0.75f, 1.0f};
  const GLfloat direction[] = {0.4f, -0.6f, 1.0f, 0.0f};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_POSITION, direction);

  // Table plane, just below z = 0.
  const double table = radius * 1.6;
  set_colour({225, 225, 225});
  glBegin(GL_QUADS);
  glNormal3d(0, 0, 1);
  glVertex3d(centre.x() - table, centre.y() - table, -0.5);
  glVertex3d(centre.x() + table, centre.y() - table, -0.5);
  glVertex3d(centre.x() + table, centre.y() + table, -0.5);
  glVertex3d(centre.x() - table, centre.y() + table, -0.5);
  glEnd();

  for (std::size_t i = 0; i < geometry.parts.size(); ++i) {
    const auto& p = geometry.parts[i];
    const common::PartType* type = options.catalog.find(p.type);
    set_colour(i < options.part_colours.size() ? options.part_colours[i] : palette(type ? type->colour : 5));
    draw_mesh(p.world_mesh);
  }

  // Contacts and arrows on top of everything, unlit.
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  if (options.highlight_contacts) {
    set_colour(palette(3), 0.3f);
    glBegin(GL_TRIANGLES);
    for (const auto& c : geometry.contacts) {
      const auto& t = geometry.surfaces[static_cast<std::size_t>(c.surface_a)].triangles_mm;
      for (Eigen::Index r = 0; r < t.rows(); ++r) glVertex3d(t(r, 0), t(r, 1), t(r, 2));
    }
    glEnd();
  }
  glLineWidth(3.0f);
  for (const auto& arrow : options.arrows) {
    const auto& m = geometry.parts[static_cast<std::size_t>(arrow.part)].world_mesh.vertices_mm;
    const Eigen::Vector3d from = (m.colwise().minCoeff() + m.colwise().maxCoeff()).transpose() / 2.0;
    const Eigen::Vector3d to = from + Eigen::Vector3d(arrow.translation_mm.x(), arrow.translation_mm.y(), 0.0);
    const Eigen::Vector3d along = (to - from).normalized(), side(-along.y(), along.x(), 0.0);
    const double head = std::min(15.0, (to - from).norm() / 2);
    set_colour(palette(7));
    glBegin(GL_LINES);
    glVertex3d(from.x(), from.y(), from.z());
    glVertex3d(to.x(), to.y(), to.z());
    glEnd();
    glBegin(GL_TRIANGLES);
    const Eigen::Vector3d base = to - along * head;
    glVertex3d(to.x(), to.y(), to.z());
    glVertex3d(base.x() + side.x() * head / 2, base.y() + side.y() * head / 2, base.z());
    glVertex3d(base.x() - side.x() * head / 2, base.y() - side.y() * head / 2, base.z());
    glEnd();
  }
  glFinish();

  Image image;
  image.width = w;
  image.height = h;
  image.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  // OpenGL's rows start at the bottom.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t from = (static_cast<std::size_t>(h - 1 - y) * w + x) * 4, to = (static_cast<std::size_t>(y) * w + x) * 3;
      for (int c = 0; c < 3; ++c) image.rgb[to + c] = rgba[from + c];
    }
  }
  return image;
}

}  // namespace feasiflow::reports
