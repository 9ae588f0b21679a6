// The OSMesa backend renders real pixels with no X display.
#include <cstdlib>
#include <gtest/gtest.h>
#include <vtkActor.h>
#include <vtkImageData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include "fixture.hpp"
#include "image.hpp"
#include "render/backend/glx_shim.h"
#include "render/backend/render_context.hpp"
#include "render/frame_renderer.hpp"

using namespace rl::render;

TEST(RenderBackend, AutoChoosesOSMesaWithoutDisplay) {
  unsetenv("DISPLAY");
  unsetenv("ROCKLAB_RENDER_BACKEND");
  EXPECT_EQ(resolve_backend(Backend::Auto), Backend::OSMesa);
  // A DISPLAY naming no X server falls back to OSMesa instead of aborting in XOpenDisplay.
  setenv("DISPLAY", ":87", 1);
  EXPECT_EQ(resolve_backend(Backend::Auto), Backend::OSMesa);
  EXPECT_EQ(resolve_backend(Backend::OSMesa), Backend::OSMesa);
  unsetenv("DISPLAY");
  EXPECT_THROW(parse_backend("wayland"), std::runtime_error);
}

TEST(RenderBackend, OSMesaDrawsARedSphereOnWhite) {
  unsetenv("DISPLAY");
  RenderContext ctx(320, 240);
  ASSERT_EQ(ctx.backend(), Backend::OSMesa);
  EXPECT_EQ(rl_glx_shim_is_active(), 1);
  EXPECT_NE(ctx.gl_renderer().find("llvmpipe"), std::string::npos) << ctx.gl_renderer();
  auto ren = vtkSmartPointer<vtkRenderer>::New();
  ren->SetBackground(1, 1, 1);
  ctx.window()->AddRenderer(ren);
  auto src = vtkSmartPointer<vtkSphereSource>::New();
  src->SetThetaResolution(32);
  src->SetPhiResolution(32);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(src->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1, 0, 0);
  ren->AddActor(actor);
  ren->ResetCamera();
  auto img = ctx.render_and_capture();
  int dims[3];
  img->GetDimensions(dims);
  ASSERT_EQ(dims[0], 320);
  ASSERT_EQ(dims[1], 240);
  auto px = [&](int x, int y, int c) {
    return static_cast<int>(img->GetScalarComponentAsDouble(x, y, 0, c));
  };
  // Centre: lit red; corner: background white.
  EXPECT_GT(px(160, 120, 0), 150);
  EXPECT_LT(px(160, 120, 1), 40);
  EXPECT_LT(px(160, 120, 2), 40);
  EXPECT_EQ(px(2, 2, 0), 255);
  EXPECT_EQ(px(2, 2, 1), 255);
  EXPECT_EQ(px(2, 2, 2), 255);
}

TEST(RenderBackend, TwoContextsInTurn) {
  unsetenv("DISPLAY");
  // A frame renderer and a plot context may live side by side; each must draw in its own buffer.
  RenderContext a(64, 64), b(96, 48);
  for (auto* ctx : {&a, &b, &a}) {
    auto ren = vtkSmartPointer<vtkRenderer>::New();
    ren->SetBackground(0, 0, 1);
    ctx->window()->AddRenderer(ren);
    auto img = ctx->render_and_capture();
    int dims[3];
    img->GetDimensions(dims);
    EXPECT_EQ(dims[0], ctx->width());
    EXPECT_EQ(static_cast<int>(img->GetScalarComponentAsDouble(5, 5, 0, 2)), 255);
    EXPECT_EQ(static_cast<int>(img->GetScalarComponentAsDouble(5, 5, 0, 0)), 0);
    ctx->window()->RemoveRenderer(ren);
  }
}

TEST(RenderBackend, ConstructingAFrameRendererCreatesNoContext) {
  FrameRenderer fr(FrameOptions{});
  EXPECT_EQ(fr.backend(), Backend::Auto); // no GL context until a picture is asked for
}

// The GLX path, when an X server is available: ROCKLAB_TEST_GLX_DISPLAY=:99 with e.g. Xvfb :99
// running (docs/RENDER.md). The shim must stay inactive and VTK's own X window must draw.
TEST(RenderBackend, GLXDrawsWhenADisplayExists) {
  const char* d = std::getenv("ROCKLAB_TEST_GLX_DISPLAY");
  if (!d || !*d) GTEST_SKIP() << "set ROCKLAB_TEST_GLX_DISPLAY to an X display to test GLX";
  setenv("DISPLAY", d, 1);
  {
    EXPECT_EQ(resolve_backend(Backend::Auto), Backend::GLX); // a reachable display
    RenderContext ctx(160, 120);
    ASSERT_EQ(ctx.backend(), Backend::GLX);
    EXPECT_EQ(rl_glx_shim_is_active(), 0);
    auto ren = vtkSmartPointer<vtkRenderer>::New();
    ren->SetBackground(0, 1, 0);
    ctx.window()->AddRenderer(ren);
    auto img = ctx.render_and_capture();
    EXPECT_EQ(static_cast<int>(img->GetScalarComponentAsDouble(3, 3, 0, 1)), 255);
    EXPECT_EQ(static_cast<int>(img->GetScalarComponentAsDouble(3, 3, 0, 0)), 0);
  }
  // A whole frame through GLX matches the OSMesa frame (both are Mesa's llvmpipe here).
  rl::render::test::FixtureOptions fo;
  fo.target_particles = 1000;
  const auto fx = rl::render::test::write_fixture("glx_frame", fo);
  FrameOptions o;
  o.width = 480;
  o.height = 270;
  o.range = std::make_pair(0.0, fo.axial_displacement);
  o.backend = Backend::GLX;
  FrameRenderer glx(o);
  glx.render_snapshot(fx.vtu.back(), fx.dir + "/glx.png");
  EXPECT_EQ(glx.backend(), Backend::GLX);
  o.backend = Backend::OSMesa;
  FrameRenderer osmesa(o);
  osmesa.render_snapshot(fx.vtu.back(), fx.dir + "/osmesa.png");
  const auto a = rl::render::test::load_png(fx.dir + "/glx.png");
  const auto b = rl::render::test::load_png(fx.dir + "/osmesa.png");
  ASSERT_EQ(a.data.size(), b.data.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i)
    differ += std::abs(a.data[i] - b.data[i]) > 24;
  EXPECT_EQ(differ, 0);
  unsetenv("DISPLAY");
}
