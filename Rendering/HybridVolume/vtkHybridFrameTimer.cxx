#include "vtkHybridFrameTimer.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtk_glew.h"

vtkStandardNewMacro(vtkHybridFrameTimer);

namespace
{
constexpr size_t RingSize = 4;
}

vtkHybridFrameTimer::vtkHybridFrameTimer() = default;

// The queries belong to a context: they are deleted in ReleaseGraphicsResources, which the
// mapper calls with the context current (VTK does when a window is finalized).
vtkHybridFrameTimer::~vtkHybridFrameTimer() = default;

//------------------------------------------------------------------------------
bool vtkHybridFrameTimer::IsSupported(vtkOpenGLRenderWindow*)
{
  if (this->Supported < 0)
  {
#ifdef GL_TIMESTAMP
    // Timer queries are core since OpenGL 3.3; VTK's contexts are 3.2 core, so ask.
    this->Supported = (GLEW_VERSION_3_3 || GLEW_ARB_timer_query) ? 1 : 0;
#else
    this->Supported = 0;
#endif
  }
  return this->Supported == 1;
}

//------------------------------------------------------------------------------
void vtkHybridFrameTimer::Begin(vtkOpenGLRenderWindow* win, long long id)
{
  this->BeginFrame = -1;
  if (!this->IsSupported(win))
  {
    return;
  }
  GLint64 now = 0;
  glGetInteger64v(GL_TIMESTAMP, &now);
  this->BeginTime = now;
  this->BeginFrame = id;
}

//------------------------------------------------------------------------------
void vtkHybridFrameTimer::End(vtkOpenGLRenderWindow* win)
{
  if (this->BeginFrame < 0 || !this->IsSupported(win))
  {
    return;
  }
  if (this->Slots.empty())
  {
    this->Slots.resize(RingSize);
    for (Slot& s : this->Slots)
    {
      glGenQueries(1, &s.Query);
    }
  }
  Slot& s = this->Slots[this->Next];
  if (s.Pending)
  {
    return; // the GPU is more than RingSize frames behind: leave this frame unmeasured
  }
  glQueryCounter(s.Query, GL_TIMESTAMP);
  // Submit now: a renderer that batches commands (llvmpipe) resolves the timestamp when the
  // batch completes, and what the application queues after the frame must not count.
  glFlush();
  s.Frame = this->BeginFrame;
  s.Begin = this->BeginTime;
  s.Pending = true;
  this->Next = (this->Next + 1) % this->Slots.size();
  this->BeginFrame = -1;
}

//------------------------------------------------------------------------------
std::vector<vtkHybridFrameTimer::Measurement> vtkHybridFrameTimer::Poll(vtkOpenGLRenderWindow* win)
{
  std::vector<Measurement> out;
  if (this->Slots.empty() || !this->IsSupported(win))
  {
    return out;
  }
  for (size_t i = 0; i < this->Slots.size(); ++i)
  {
    Slot& s = this->Slots[(this->Next + i) % this->Slots.size()]; // oldest first
    if (!s.Pending)
    {
      continue;
    }
    GLint available = 0;
    glGetQueryObjectiv(s.Query, GL_QUERY_RESULT_AVAILABLE, &available);
    if (!available)
    {
      break; // later ones are not done either
    }
    GLuint64 end = 0;
    glGetQueryObjectui64v(s.Query, GL_QUERY_RESULT, &end);
    s.Pending = false;
    Measurement m;
    m.Frame = s.Frame;
    m.Milliseconds = 1e-6 * (static_cast<double>(end) - static_cast<double>(s.Begin));
    if (m.Milliseconds >= 0.0)
    {
      out.push_back(m);
    }
  }
  return out;
}

//------------------------------------------------------------------------------
void vtkHybridFrameTimer::ReleaseGraphicsResources(vtkOpenGLRenderWindow*)
{
  for (Slot& s : this->Slots)
  {
    if (s.Query)
    {
      glDeleteQueries(1, &s.Query);
    }
  }
  this->Slots.clear();
  this->Next = 0;
  this->BeginFrame = -1;
  this->Supported = -1;
}

//------------------------------------------------------------------------------
void vtkHybridFrameTimer::AbandonGraphicsResources()
{
  this->Slots.clear();
  this->Next = 0;
  this->BeginFrame = -1;
  this->Supported = -1;
}

//------------------------------------------------------------------------------
void vtkHybridFrameTimer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Supported: " << this->Supported << "\n";
  os << indent << "Queries: " << this->Slots.size() << "\n";
}
