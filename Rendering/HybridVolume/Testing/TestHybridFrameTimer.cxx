// vtkHybridFrameTimer: a frame's cost from its start to the GPU's completion of its last
// command, read back without waiting. The measurement arrives (Poll never blocks, so a few
// tries), names its frame, and agrees with the wall clock of the same work waited for with
// glFinish; GPU work queued after End() is not counted; ReleaseGraphicsResources is clean.
#include "hybridTestUtilities.h"

#include "vtkHybridFrameTimer.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkShaderProgram.h"
#include "vtk_glew.h"

#include <memory>

#include <chrono>
#include <iostream>
#include <string>
#include <thread>

using namespace hybridtest;

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

// GPU work proportional to n: a full-window quad whose fragments loop n times.
std::unique_ptr<vtkOpenGLQuadHelper> Quad;
void Work(vtkOpenGLRenderWindow* win, int n)
{
  if (!Quad)
  {
    Quad.reset(new vtkOpenGLQuadHelper(win, nullptr,
      "//VTK::System::Dec\n"
      "uniform int n;\n"
      "in vec2 texCoord;\n"
      "//VTK::Output::Dec\n"
      "void main() { float x = texCoord.x; for (int i = 0; i < n; ++i) { x = sin(x * 1.3 + 0.1); }\n"
      "  gl_FragData[0] = vec4(x, texCoord.y, 0.0, 1.0); }\n",
      ""));
  }
  if (!Quad->Program)
  {
    std::cout << "  FAILED: the work shader did not compile\n";
    return;
  }
  win->GetShaderCache()->ReadyShaderProgram(Quad->Program);
  if (!Quad->Program->SetUniformi("n", n))
  {
    std::cout << "  FAILED: uniform n\n";
  }
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, 256, 256); // VTK leaves its own viewport and scissor
  Quad->Render();
}
}

int main()
{
  Scene s;
  if (!s.Init(256, 256))
    return 125;
  s.Window->Render();
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(s.Window);
  vtkNew<vtkHybridFrameTimer> timer;
  if (!timer->IsSupported(win))
  {
    std::cout << "SKIP: no timer queries in this context\n";
    return 125;
  }
  // One frame, waited for: the measurement agrees with the wall clock.
  Work(win, 1); // compile
  glFinish();
  const auto t0 = std::chrono::steady_clock::now();
  timer->Begin(win, 7);
  Work(win, 400);
  timer->End(win);
  glFinish();
  const double wall =
    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::vector<vtkHybridFrameTimer::Measurement> m;
  for (int tries = 0; tries < 100 && m.empty(); ++tries)
  {
    m = timer->Poll(win);
    if (m.empty())
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  Check(m.size() == 1 && m[0].Frame == 7, "the frame's measurement arrives, named");
  if (!m.empty())
  {
    std::cout << "  measured " << m[0].Milliseconds << " ms, wall clock " << wall << " ms\n";
    Check(m[0].Milliseconds > 0.0 && m[0].Milliseconds <= wall * 1.05 + 0.5,
      "no more than the wall clock of the same work");
    Check(m[0].Milliseconds >= 0.3 * wall, "and most of it (the GPU's tail included)");
  }
  Check(timer->Poll(win).empty(), "each frame is reported once");

  // More work, more cost; work after End() does not count.
  timer->Begin(win, 8);
  Work(win, 50);
  timer->End(win);
  Work(win, 2000);
  glFinish();
  timer->Begin(win, 9);
  Work(win, 1000);
  timer->End(win);
  glFinish();
  std::vector<vtkHybridFrameTimer::Measurement> two;
  for (int tries = 0; tries < 100 && two.size() < 2; ++tries)
  {
    for (const auto& x : timer->Poll(win))
      two.push_back(x);
    if (two.size() < 2)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  Check(two.size() == 2 && two[0].Frame == 8 && two[1].Frame == 9, "oldest first");
  if (two.size() == 2)
  {
    std::cout << "  frame 8 (50 iterations, 2000 after End): " << two[0].Milliseconds
              << " ms; frame 9 (1000 iterations): " << two[1].Milliseconds << " ms\n";
    Check(two[1].Milliseconds > 2.0 * two[0].Milliseconds,
      "cost follows the frame's own work, not what came after it");
  }
  timer->ReleaseGraphicsResources(win);
  Quad.reset();
  Check(glGetError() == GL_NO_ERROR, "released without GL errors");
  if (Failures)
  {
    std::cout << "FAILED (" << Failures << " failures)\n";
    return 1;
  }
  std::cout << "all passed\n";
  return 0;
}
