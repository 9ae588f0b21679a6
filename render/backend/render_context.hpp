// A VTK render window that works with or without an X display.
//
// OSMesa (default without DISPLAY): an OSMesa core-profile context drives a
// vtkGenericOpenGLRenderWindow; backend/glx_shim.c answers GLEW's GLX queries meanwhile.
// GLX (default with DISPLAY): VTK's own X window, off-screen; the shim stays inactive.
#pragma once

#include <memory>
#include <string>
#include <vtkSmartPointer.h>

class vtkRenderWindow;
class vtkImageData;

namespace rl::render {

enum class Backend { Auto, OSMesa, GLX };

// Auto → GLX when DISPLAY is set, non-empty and names a reachable X server, else OSMesa. The
// environment variable ROCKLAB_RENDER_BACKEND=osmesa|glx overrides Auto.
Backend resolve_backend(Backend requested);
Backend parse_backend(const std::string& name); // "auto", "osmesa", "glx"; throws otherwise
const char* backend_name(Backend b);

class RenderContext {
public:
  RenderContext(int width, int height, Backend backend = Backend::Auto);
  ~RenderContext();
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;

  vtkRenderWindow* window();
  Backend backend() const;
  int width() const;
  int height() const;
  void resize(int width, int height);

  // Renders the window and reads back its pixels (RGB, bottom row first as VTK images are).
  vtkSmartPointer<vtkImageData> render_and_capture();
  // Renders and writes a PNG; throws naming the file if it cannot be written.
  void render_to_png(const std::string& path);

  // The renderer string of the GL context ("llvmpipe ..."); for reports and tests.
  std::string gl_renderer();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes an RGB(A) image as PNG; throws naming the file on failure.
void write_png(vtkImageData* image, const std::string& path);

} // namespace rl::render
