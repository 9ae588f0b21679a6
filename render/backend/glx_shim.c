/* GLX answers for GLEW while an OSMesa context is current.
 *
 * Why: Debian's VTK 9.1 is built for GLX only. vtkOpenGLRenderWindow::OpenGLInitContext calls
 * glewInit(), and Debian's GLEW (built for GLX) then
 *   1. loads every GL entry point through glXGetProcAddressARB, which in glvnd's libGLX returns
 *      dispatch stubs that do nothing unless a *GLX* context is current, and
 *   2. runs glxewInit(), which fails with "no GLX display" unless glXGetCurrentDisplay() is
 *      non-null, then calls glXQueryVersion / glXGetClientString on that display.
 * So under OSMesa we answer those five calls ourselves: GL names resolve through
 * OSMesaGetProcAddress, the display is a dummy that is never dereferenced by anyone but us, and
 * GLX reports version 1.4 with no extensions.
 *
 * Inactive (plain forwarding to the next definition, i.e. glvnd's libGLX, via RTLD_NEXT) unless
 * rl_glx_shim_set_active(1) was called by the OSMesa backend; the GLX backend never activates it.
 * The symbols are exported from the executable (see render/CMakeLists.txt) so that the dynamic
 * linker finds them before libGLX's. */
#define _GNU_SOURCE
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <stddef.h>
#include <string.h>

typedef struct _XDisplay Display;
typedef void (*rl_gl_fn)(void);

static int rl_shim_active = 0;
static char rl_dummy_display[64]; /* address only: handed to GLEW, which passes it back to us */

void rl_glx_shim_set_active(int active) {
  rl_shim_active = active;
}
int rl_glx_shim_is_active(void) {
  return rl_shim_active;
}

static void* rl_next(const char* name) {
  return dlsym(RTLD_NEXT, name);
}

Display* glXGetCurrentDisplay(void) {
  if (rl_shim_active) return (Display*)rl_dummy_display;
  Display* (*real)(void) = (Display * (*)(void)) rl_next("glXGetCurrentDisplay");
  return real ? real() : NULL;
}

int glXQueryVersion(Display* dpy, int* major, int* minor) {
  if (rl_shim_active) {
    if (major) *major = 1;
    if (minor) *minor = 4;
    return 1;
  }
  int (*real)(Display*, int*, int*) = (int (*)(Display*, int*, int*))rl_next("glXQueryVersion");
  return real ? real(dpy, major, minor) : 0;
}

const char* glXGetClientString(Display* dpy, int name) {
  if (rl_shim_active) return ""; /* no GLX extensions */
  const char* (*real)(Display*, int) =
      (const char* (*)(Display*, int))rl_next("glXGetClientString");
  return real ? real(dpy, name) : NULL;
}

static rl_gl_fn rl_osmesa_lookup(const char* name) {
  /* GLEW fetches even the GLX 1.2+ core through the loader; give it our answers. */
  if (strcmp(name, "glXGetCurrentDisplay") == 0) return (rl_gl_fn)glXGetCurrentDisplay;
  if (strcmp(name, "glXQueryVersion") == 0) return (rl_gl_fn)glXQueryVersion;
  if (strcmp(name, "glXGetClientString") == 0) return (rl_gl_fn)glXGetClientString;
  if (strncmp(name, "glX", 3) == 0) return NULL; /* other GLX functions: "not supported" */
  return (rl_gl_fn)OSMesaGetProcAddress(name);
}

rl_gl_fn glXGetProcAddressARB(const unsigned char* name) {
  if (rl_shim_active) return rl_osmesa_lookup((const char*)name);
  rl_gl_fn (*real)(const unsigned char*) =
      (rl_gl_fn(*)(const unsigned char*))rl_next("glXGetProcAddressARB");
  return real ? real(name) : NULL;
}

rl_gl_fn glXGetProcAddress(const unsigned char* name) {
  if (rl_shim_active) return rl_osmesa_lookup((const char*)name);
  rl_gl_fn (*real)(const unsigned char*) =
      (rl_gl_fn(*)(const unsigned char*))rl_next("glXGetProcAddress");
  return real ? real(name) : NULL;
}
