// hybridvr-soak: a long run of vtkHybridVolumeRayCastMapper that records, against the frame
// number, the process's memory, the OpenGL objects that exist and the frame time.
//
//   hybridvr-soak [--frames N] [--sample-every K] [--csv FILE] [--summary FILE.json] [--check]
//                 [--warmup F] [--release-every R] [--inject-leak heap|gl] [--expect-growth]
//                 [--quiet]
//
// Every frame the camera moves (azimuth, and an elevation that swings up and down); every 5th
// frame the transfer function is edited (an opacity node moves, a colour changes), so the table,
// the macro-cell classification and the table texture are rebuilt; every 23rd frame the window
// is resized (four sizes in turn); every 16th frame one setting changes in a fixed cycle of six
// (plain, shading, nearest interpolation, hole filling by points, SlabSteps 8, MIP), so the
// passes' shaders are recomposed; every 250th frame (--release-every, 0: never) the mapper's
// graphics resources are released (ReleaseGraphicsResources, the public way an application
// drops them). Every size and setting
// has been seen once within the first 96 frames, before the default warm-up ends. Only the
// mapper's public API (vtkHybridVolumeRayCastMapper.h) is used.
//
// Measured per frame: the wall time of vtkRenderWindow::Render() followed by glFinish, the
// mapper's own frame time, the resident set size (/proc/self/statm) and the bytes malloc has
// handed out and not got back (mallinfo2: exact, no page rounding; under AddressSanitizer its
// allocator's own count, __sanitizer_get_current_allocated_bytes). Every K frames (default 10)
// the OpenGL objects are counted: for each kind (texture, buffer, framebuffer, renderbuffer,
// vertex array, query, program, shader) the driver's next free name is found by generating one
// and deleting it again, and every name below it is probed with glIsTexture, glIsBuffer, ...
// (names are per context and the mapper uses one, so this counts every object that exists:
// VTK's and the window's too). Probing stops at 2^20 names per kind; the count is then a lower
// bound and the run says so.
//
// --check judges growth after a warm-up (default: the first fifth of the frames, at least 100):
// the heap and the GL objects must not grow. Growth is measured robustly, so that one slow
// frame or a resize does not decide it: the Theil-Sen slope (the median of the slopes between
// all pairs of samples) of the heap in use and of the GL object count over the frames after
// the warm-up, and the increase of the medians from the second quarter to the last quarter of
// the run. Limits: heap slope below 24 KiB a frame and median increase below 4 MiB. A clean
// 500-frame run on llvmpipe measures 6-11 KiB a frame and +1.6-2.1 MiB: the mapper composes a
// new shader variant whenever a combination of the cycled settings first occurs (they keep
// appearing for about 1,000 frames; Mesa keeps 0.5-1 MiB of heap per compiled program), and
// the heap wanders within +-1 MiB as resources are released and re-created. Over 10,000 frames
// the slope after the warm-up is under 0.1 KiB a frame. The injected leak of the tests below
// (64 KiB a frame) is well above the limit; GL slope below one object per
// 500 frames, and at most 4 objects more at the end (the maximum over the last quarter) than at
// the maximum of the first half after the warm-up (the mapper makes per-tile textures as a view
// needs them, so the count depends a little on the view). The RSS is reported, not judged (the
// allocator keeps pages it got back, and llvmpipe's code memory grows with each new shader
// variant; under AddressSanitizer it also holds the allocator's quarantine of freed blocks).
// --inject-leak (tests of the check itself): heap leaks 64 KiB a frame, gl leaks one texture a
// frame (created through VTK and never released). --expect-growth inverts the verdict: the run
// passes only when --check found the growth.
//
// Exit status: 0 passed, 1 a criterion failed (or an expected growth was not found), 2 usage,
// 125 no OpenGL window (skipped).

#include "vtkHybridRenderWindowFactory.h"
#include "vtkHybridVolumeRayCastMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include "vtkAutoInit.h"
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingVolumeOpenGL2);

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <malloc.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define HYBRIDVR_SOAK_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HYBRIDVR_SOAK_ASAN 1
#endif
#endif
#ifndef HYBRIDVR_SOAK_ASAN
#define HYBRIDVR_SOAK_ASAN 0
#endif
#if HYBRIDVR_SOAK_ASAN
// From <sanitizer/allocator_interface.h> (exported by libasan; GCC ships no header for it).
extern "C" size_t __sanitizer_get_current_allocated_bytes();
#endif

namespace
{
constexpr GLuint ProbeLimit = 1u << 20;

struct Options
{
  int Frames = 500;
  int SampleEvery = 10;
  int Warmup = -1;
  int ReleaseEvery = 250;
  std::string Csv;
  std::string Summary;
  bool Check = false;
  std::string InjectLeak;
  bool ExpectGrowth = false;
  bool Quiet = false;
  bool FixedStages = false; // AdaptiveStages off: the same passes every run
};

// OpenGL objects of the current context, by kind.
struct GLCounts
{
  static constexpr int Kinds = 8;
  long long Count[Kinds] = {};
  GLuint NextName[Kinds] = {};
  bool Truncated = false;
  long long Total() const
  {
    long long t = 0;
    for (long long c : this->Count)
    {
      t += c;
    }
    return t;
  }
  static const char* Name(int k)
  {
    static const char* names[Kinds] = { "textures", "buffers", "framebuffers", "renderbuffers",
      "vertex_arrays", "queries", "programs", "shaders" };
    return names[k];
  }
};

// The next name the driver would give, found by generating one and deleting it again.
GLuint NextName(int kind)
{
  GLuint name = 0;
  switch (kind)
  {
    case 0:
      glGenTextures(1, &name);
      glDeleteTextures(1, &name);
      break;
    case 1:
      glGenBuffers(1, &name);
      glDeleteBuffers(1, &name);
      break;
    case 2:
      glGenFramebuffers(1, &name);
      glDeleteFramebuffers(1, &name);
      break;
    case 3:
      glGenRenderbuffers(1, &name);
      glDeleteRenderbuffers(1, &name);
      break;
    case 4:
      glGenVertexArrays(1, &name);
      glDeleteVertexArrays(1, &name);
      break;
    case 5:
      glGenQueries(1, &name);
      glDeleteQueries(1, &name);
      break;
    default: // programs and shaders share one name space
      name = glCreateShader(GL_VERTEX_SHADER);
      glDeleteShader(name);
      break;
  }
  return name;
}

bool Exists(int kind, GLuint name)
{
  switch (kind)
  {
    case 0:
      return glIsTexture(name) == GL_TRUE;
    case 1:
      return glIsBuffer(name) == GL_TRUE;
    case 2:
      return glIsFramebuffer(name) == GL_TRUE;
    case 3:
      return glIsRenderbuffer(name) == GL_TRUE;
    case 4:
      return glIsVertexArray(name) == GL_TRUE;
    case 5:
      return glIsQuery(name) == GL_TRUE;
    case 6:
      return glIsProgram(name) == GL_TRUE;
    default:
      return glIsShader(name) == GL_TRUE;
  }
}

GLCounts CountGLObjects(vtkRenderWindow* window)
{
  window->MakeCurrent();
  GLCounts counts;
  for (int k = 0; k < GLCounts::Kinds; ++k)
  {
    // A driver that hands out the lowest free name may give one below existing objects; the
    // probe still covers every name up to the largest seen so far (the next name is an upper
    // bound for drivers that count up, as Mesa does, and never below the live names' count).
    GLuint next = NextName(k);
    GLuint bound = std::max<GLuint>(next, 64);
    if (bound > ProbeLimit)
    {
      bound = ProbeLimit;
      counts.Truncated = true;
    }
    counts.NextName[k] = next;
    for (GLuint name = 1; name <= bound; ++name)
    {
      counts.Count[k] += Exists(k, name) ? 1 : 0;
    }
  }
  while (glGetError() != GL_NO_ERROR)
  {
  }
  return counts;
}

long long ResidentKiB()
{
  std::ifstream statm("/proc/self/statm");
  long long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<long long>(sysconf(_SC_PAGESIZE)) / 1024;
}

long long HeapInUseKiB()
{
#if HYBRIDVR_SOAK_ASAN
  // ASan's allocator replaces malloc: mallinfo2 would say 0.
  return static_cast<long long>(__sanitizer_get_current_allocated_bytes() / 1024);
#else
  const struct mallinfo2 info = mallinfo2();
  return static_cast<long long>((info.uordblks + info.hblkhd) / 1024);
#endif
}

// A 64^3 float volume: two lobes and a shell with fine ripples, empty space around them.
vtkSmartPointer<vtkImageData> MakeVolume()
{
  const int n = 64;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetOrigin(-(n - 1) / 2.0, -(n - 1) / 2.0, -(n - 1) / 2.0);
  image->AllocateScalars(VTK_FLOAT, 1);
  float* v = static_cast<float*>(image->GetScalarPointer());
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const double x = 2.0 * i / (n - 1) - 1.0, y = 2.0 * j / (n - 1) - 1.0,
                     z = 2.0 * k / (n - 1) - 1.0;
        const double a = std::exp(-8.0 * ((x - 0.3) * (x - 0.3) + y * y + z * z));
        const double b = std::exp(-8.0 * ((x + 0.3) * (x + 0.3) + y * y + z * z));
        const double r = std::sqrt(x * x + y * y + z * z);
        const double shell = std::fabs(r - 0.75) < 0.06 ? 0.5 + 0.2 * std::sin(20.0 * x) : 0.0;
        *v++ = static_cast<float>(std::max(a + b, shell));
      }
    }
  }
  return image;
}

// Median of the slopes between all pairs of points (at most 1000 points are used, evenly).
double TheilSen(const std::vector<double>& x, const std::vector<double>& y)
{
  std::vector<size_t> use;
  const size_t n = x.size();
  const size_t stride = std::max<size_t>(1, n / 1000);
  for (size_t i = 0; i < n; i += stride)
  {
    use.push_back(i);
  }
  std::vector<double> slopes;
  for (size_t a = 0; a < use.size(); ++a)
  {
    for (size_t b = a + 1; b < use.size(); ++b)
    {
      const double dx = x[use[b]] - x[use[a]];
      if (dx > 0.0)
      {
        slopes.push_back((y[use[b]] - y[use[a]]) / dx);
      }
    }
  }
  if (slopes.empty())
  {
    return 0.0;
  }
  std::nth_element(slopes.begin(), slopes.begin() + slopes.size() / 2, slopes.end());
  return slopes[slopes.size() / 2];
}

double Median(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The values of y whose x lies in [x0, x1).
std::vector<double> Between(
  const std::vector<double>& x, const std::vector<double>& y, double x0, double x1)
{
  std::vector<double> out;
  for (size_t i = 0; i < x.size(); ++i)
  {
    if (x[i] >= x0 && x[i] < x1)
    {
      out.push_back(y[i]);
    }
  }
  return out;
}

struct Growth
{
  double Slope = 0.0;          // per frame (Theil-Sen)
  double MedianIncrease = 0.0; // median of the last quarter - median of the second quarter
  double FirstHalfMax = 0.0;   // maximum over [warm-up, middle)
  double LastQuarterMax = 0.0; // maximum over the last quarter
};

Growth Measure(const std::vector<double>& frame, const std::vector<double>& value, int warmup,
  int frames)
{
  std::vector<double> x, y;
  for (size_t i = 0; i < frame.size(); ++i)
  {
    if (frame[i] >= warmup)
    {
      x.push_back(frame[i]);
      y.push_back(value[i]);
    }
  }
  Growth g;
  g.Slope = TheilSen(x, y);
  const double span = frames - warmup;
  const double q1 = warmup + 0.25 * span, q2 = warmup + 0.5 * span, q3 = warmup + 0.75 * span;
  g.MedianIncrease = Median(Between(x, y, q3, frames)) - Median(Between(x, y, q1, q2));
  std::vector<double> first = Between(x, y, warmup, q2), last = Between(x, y, q3, frames);
  g.FirstHalfMax = first.empty() ? 0.0 : *std::max_element(first.begin(), first.end());
  g.LastQuarterMax = last.empty() ? 0.0 : *std::max_element(last.begin(), last.end());
  return g;
}

int Usage(const char* why)
{
  std::cerr << "hybridvr-soak: " << why << "\n"
            << "usage: hybridvr-soak [--frames N] [--sample-every K] [--csv FILE] [--summary "
               "FILE.json] [--check] [--warmup F] [--release-every R] [--inject-leak heap|gl] "
               "[--expect-growth] [--fixed-stages] [--quiet]\n";
  return 2;
}

bool ParseInt(const char* text, int lo, int& out)
{
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (!end || *end || v < lo || v > 100000000)
  {
    return false;
  }
  out = static_cast<int>(v);
  return true;
}
}

int main(int argc, char* argv[])
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const bool hasValue = i + 1 < argc;
    if (a == "--frames" && hasValue)
    {
      if (!ParseInt(argv[++i], 1, o.Frames))
        return Usage("--frames needs an integer >= 1");
    }
    else if (a == "--sample-every" && hasValue)
    {
      if (!ParseInt(argv[++i], 1, o.SampleEvery))
        return Usage("--sample-every needs an integer >= 1");
    }
    else if (a == "--warmup" && hasValue)
    {
      if (!ParseInt(argv[++i], 0, o.Warmup))
        return Usage("--warmup needs an integer >= 0");
    }
    else if (a == "--release-every" && hasValue)
    {
      if (!ParseInt(argv[++i], 0, o.ReleaseEvery))
        return Usage("--release-every needs an integer >= 0");
    }
    else if (a == "--csv" && hasValue)
      o.Csv = argv[++i];
    else if (a == "--summary" && hasValue)
      o.Summary = argv[++i];
    else if (a == "--check")
      o.Check = true;
    else if (a == "--inject-leak" && hasValue)
    {
      o.InjectLeak = argv[++i];
      if (o.InjectLeak != "heap" && o.InjectLeak != "gl")
        return Usage("--inject-leak takes heap or gl");
    }
    else if (a == "--expect-growth")
      o.ExpectGrowth = true;
    else if (a == "--quiet")
      o.Quiet = true;
    else if (a == "--fixed-stages")
      o.FixedStages = true;
    else
      return Usage(("unknown or incomplete argument " + a).c_str());
  }
  if (o.Warmup < 0)
  {
    o.Warmup = std::max(100, o.Frames / 5);
  }
  if (o.Check && o.Frames < o.Warmup + 100)
  {
    return Usage("--check needs at least 100 frames after the warm-up");
  }

  auto window = vtkSmartPointer<vtkRenderWindow>::Take(
    vtkHybridRenderWindowFactory::CreateRenderWindow(nullptr));
  if (!window)
  {
    std::cout << "SKIP: no OpenGL window: " << vtkHybridRenderWindowFactory::GetLastError()
              << "\n";
    return 125;
  }
  const int sizes[4][2] = { { 128, 128 }, { 160, 112 }, { 96, 144 }, { 144, 144 } };
  window->SetSize(sizes[0][0], sizes[0][1]);
  window->SetMultiSamples(0);
  window->SetAlphaBitPlanes(1);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.1, 0.1, 0.15);
  window->AddRenderer(renderer);

  vtkNew<vtkHybridVolumeRayCastMapper> mapper;
  mapper->SetInputData(MakeVolume());
  mapper->SetSampleDistance(0.5);
  mapper->SetSlabSteps(32);
  // With AdaptiveStages the mapper's choice of passes follows measured frame times, so which
  // shader variants exist, and when they are first compiled (GL programs, Mesa's heap), depends
  // on the machine's load; --fixed-stages makes every run build the same ones within the first
  // cycle of settings, so that a short run's growth check sees only real growth.
  mapper->SetAdaptiveStages(!o.FixedStages);
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  property->SetAmbient(0.3);
  property->SetDiffuse(0.7);
  property->SetSpecular(0.2);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0, 0, 0);
  camera->SetPosition(0, -160, 40);
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(30);

  auto editTransferFunction = [&](int frame) {
    const double phase = 0.05 * frame;
    const double threshold = 0.25 + 0.1 * std::sin(phase);
    opacity->RemoveAllPoints();
    opacity->AddPoint(0.0, 0.0);
    opacity->AddPoint(threshold, 0.0);
    opacity->AddPoint(threshold + 0.2, 0.3 + 0.2 * std::cos(phase));
    opacity->AddPoint(1.0, 0.9);
    color->RemoveAllPoints();
    color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
    color->AddRGBPoint(0.5, 1.0, 0.5 + 0.4 * std::sin(phase), 0.2);
    color->AddRGBPoint(1.0, 1.0, 1.0, 0.8);
  };
  auto configure = [&](int step) {
    // The fixed cycle of settings (one change every 16 frames).
    property->SetShade(step % 6 == 1 ? 1 : 0);
    property->SetInterpolationType(step % 6 == 2 ? VTK_NEAREST_INTERPOLATION : VTK_LINEAR_INTERPOLATION);
    mapper->SetHoleFillMode(step % 6 == 3 ? vtkHybridVolumeRayCastMapper::HOLE_FILL_POINTS
                                          : vtkHybridVolumeRayCastMapper::HOLE_FILL_PIXELS);
    mapper->SetSlabSteps(step % 6 == 4 ? 8 : 32);
    mapper->SetBlendMode(step % 6 == 5 ? vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND
                                       : vtkVolumeMapper::COMPOSITE_BLEND);
  };
  editTransferFunction(0);
  configure(0);

  std::vector<double> frameNumber, wallMs, mapperMs, rss, heap;
  std::vector<int> widths, heights;
  std::vector<double> glFrame, glTotal;
  std::vector<GLCounts> glCounts;
  std::vector<std::vector<char>> heapLeak;
  std::vector<vtkSmartPointer<vtkTextureObject>> glLeak;
  bool truncated = false;
  int errors = 0;
  using Clock = std::chrono::steady_clock;
  const Clock::time_point runStart = Clock::now();

  for (int f = 0; f < o.Frames; ++f)
  {
    // Around the volume at 0.9 degrees a frame, the elevation swinging within +-20 degrees.
    const double azimuth = vtkMath::RadiansFromDegrees(-90.0 + 0.9 * f);
    const double elevation = vtkMath::RadiansFromDegrees(20.0 * std::sin(0.013 * f));
    camera->SetFocalPoint(0, 0, 0);
    camera->SetPosition(165.0 * std::cos(azimuth) * std::cos(elevation),
      165.0 * std::sin(azimuth) * std::cos(elevation), 165.0 * std::sin(elevation));
    camera->SetViewUp(0, 0, 1);
    if (f % 5 == 4)
    {
      editTransferFunction(f);
    }
    if (f % 23 == 22)
    {
      const int* s = sizes[(f / 23 + 1) % 4];
      window->SetSize(s[0], s[1]);
    }
    if (f % 16 == 15)
    {
      configure(f / 16 + 1);
    }
    if (o.ReleaseEvery > 0 && f % o.ReleaseEvery == o.ReleaseEvery - 1)
    {
      mapper->ReleaseGraphicsResources(window);
    }
    renderer->ResetCameraClippingRange();

    const Clock::time_point t0 = Clock::now();
    window->Render();
    window->MakeCurrent();
    glFinish();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!mapper->GetLastError().empty())
    {
      ++errors;
      if (errors <= 5)
      {
        std::cerr << "frame " << f << ": " << mapper->GetLastError() << "\n";
      }
    }
    if (o.InjectLeak == "heap")
    {
      heapLeak.emplace_back(64 * 1024, static_cast<char>(f)); // touched: resident too
    }
    else if (o.InjectLeak == "gl")
    {
      auto texture = vtkSmartPointer<vtkTextureObject>::New();
      texture->SetContext(vtkOpenGLRenderWindow::SafeDownCast(window));
      texture->Allocate2D(4, 4, 4, VTK_UNSIGNED_CHAR);
      glLeak.push_back(texture); // never released while the run lasts
    }
    frameNumber.push_back(f);
    widths.push_back(window->GetSize()[0]);
    heights.push_back(window->GetSize()[1]);
    wallMs.push_back(ms);
    mapperMs.push_back(mapper->GetLastFrameMilliseconds());
    rss.push_back(static_cast<double>(ResidentKiB()));
    heap.push_back(static_cast<double>(HeapInUseKiB()));
    if (f % o.SampleEvery == 0 || f == o.Frames - 1)
    {
      GLCounts c = CountGLObjects(window);
      truncated = truncated || c.Truncated;
      glFrame.push_back(f);
      glTotal.push_back(static_cast<double>(c.Total()));
      glCounts.push_back(c);
    }
    if (!o.Quiet && (f % 500 == 0 || f == o.Frames - 1))
    {
      std::cout << "frame " << f << ": " << ms << " ms, RSS " << rss.back() / 1024.0
                << " MiB, heap " << heap.back() / 1024.0 << " MiB, GL objects "
                << (glTotal.empty() ? 0.0 : glTotal.back()) << std::endl;
    }
  }
  const double runSeconds = std::chrono::duration<double>(Clock::now() - runStart).count();

  if (!o.Csv.empty())
  {
    std::ofstream csv(o.Csv);
    csv << "frame,width,height,frame_ms,mapper_ms,rss_kib,heap_kib,gl_total";
    for (int k = 0; k < GLCounts::Kinds; ++k)
    {
      csv << ",gl_" << GLCounts::Name(k);
    }
    csv << "\n";
    size_t g = 0;
    for (size_t i = 0; i < frameNumber.size(); ++i)
    {
      const int f = static_cast<int>(frameNumber[i]);
      csv << f << "," << widths[i] << "," << heights[i] << "," << wallMs[i] << "," << mapperMs[i] << ","
          << rss[i] << "," << heap[i];
      if (g < glFrame.size() && glFrame[g] == frameNumber[i])
      {
        csv << "," << glTotal[g];
        for (int k = 0; k < GLCounts::Kinds; ++k)
        {
          csv << "," << glCounts[g].Count[k];
        }
        ++g;
      }
      else
      {
        csv << std::string(1 + GLCounts::Kinds, ',');
      }
      csv << "\n";
    }
    if (!csv)
    {
      std::cerr << "hybridvr-soak: could not write " << o.Csv << "\n";
      return 1;
    }
  }

  const Growth heapGrowth = Measure(frameNumber, heap, o.Warmup, o.Frames);
  const Growth rssGrowth = Measure(frameNumber, rss, o.Warmup, o.Frames);
  const Growth glGrowth = Measure(glFrame, glTotal, o.Warmup, o.Frames);
  const Growth timeGrowth = Measure(frameNumber, wallMs, o.Warmup, o.Frames);
  const double heapSlopeLimit = 24.0;         // KiB a frame
  const double heapIncreaseLimit = 4096.0;    // KiB
  const double glSlopeLimit = 1.0 / 500.0;    // objects a frame
  const double glMaxIncrease = 4.0;           // objects
  const bool heapOk =
    heapGrowth.Slope < heapSlopeLimit && heapGrowth.MedianIncrease < heapIncreaseLimit;
  const bool glOk = glGrowth.Slope < glSlopeLimit &&
    glGrowth.LastQuarterMax <= glGrowth.FirstHalfMax + glMaxIncrease;
  const bool grew = !heapOk || !glOk;

  std::ostringstream s;
  s << "{\"frames\": " << o.Frames << ", \"warmup\": " << o.Warmup
    << ", \"release_every\": " << o.ReleaseEvery << ", \"seconds\": " << runSeconds
    << ", \"errors\": " << errors
    << ", \"asan\": " << (HYBRIDVR_SOAK_ASAN ? "true" : "false")
    << ", \"inject_leak\": \"" << o.InjectLeak << "\""
    << ",\n \"heap_kib\": {\"first\": " << heap.front() << ", \"last\": " << heap.back()
    << ", \"slope_per_frame\": " << heapGrowth.Slope
    << ", \"median_increase\": " << heapGrowth.MedianIncrease << "}"
    << ",\n \"rss_kib\": {\"first\": " << rss.front() << ", \"last\": " << rss.back()
    << ", \"max\": " << *std::max_element(rss.begin(), rss.end())
    << ", \"slope_per_frame\": " << rssGrowth.Slope
    << ", \"median_increase\": " << rssGrowth.MedianIncrease << "}"
    << ",\n \"gl_objects\": {\"first\": " << glTotal.front() << ", \"last\": " << glTotal.back()
    << ", \"max\": " << *std::max_element(glTotal.begin(), glTotal.end())
    << ", \"slope_per_frame\": " << glGrowth.Slope
    << ", \"first_half_max\": " << glGrowth.FirstHalfMax
    << ", \"last_quarter_max\": " << glGrowth.LastQuarterMax
    << ", \"probe_truncated\": " << (truncated ? "true" : "false") << ", \"last_by_kind\": {";
  for (int k = 0; k < GLCounts::Kinds; ++k)
  {
    s << (k ? ", " : "") << "\"" << GLCounts::Name(k) << "\": " << glCounts.back().Count[k];
  }
  s << "}, \"next_names\": {";
  for (int k = 0; k < GLCounts::Kinds; ++k)
  {
    s << (k ? ", " : "") << "\"" << GLCounts::Name(k) << "\": " << glCounts.back().NextName[k];
  }
  s << "}}"
    << ",\n \"frame_ms\": {\"median\": " << Median(wallMs)
    << ", \"median_after_warmup\": " << Median(Between(frameNumber, wallMs, o.Warmup, o.Frames))
    << ", \"max\": " << *std::max_element(wallMs.begin(), wallMs.end())
    << ", \"slope_per_frame\": " << timeGrowth.Slope << "}";
  if (o.Check)
  {
    s << ",\n \"check\": {\"heap\": \"" << (heapOk ? "flat" : "GROWS")
      << "\", \"gl\": \"" << (glOk ? "flat" : "GROWS") << "\", \"expect_growth\": "
      << (o.ExpectGrowth ? "true" : "false") << "}";
  }
  s << "}\n";
  std::cout << s.str();
  if (!o.Summary.empty())
  {
    std::ofstream summary(o.Summary);
    summary << s.str();
  }
  if (truncated)
  {
    std::cout << "note: some GL name space went beyond " << ProbeLimit
              << " names; the counts are lower bounds\n";
  }
  for (auto& texture : glLeak)
  {
    texture->ReleaseGraphicsResources(window);
  }
  glLeak.clear();

  if (errors > 0)
  {
    std::cout << "FAIL: " << errors << " frames reported an error\n";
    return 1;
  }
  if (!o.Check)
  {
    return 0;
  }
  if (o.ExpectGrowth)
  {
    std::cout << (grew ? "PASS: the check found the injected growth\n"
                       : "FAIL: the injected leak was not detected\n");
    return grew ? 0 : 1;
  }
  if (!heapOk)
  {
    std::cout << "FAIL: the heap grows: " << heapGrowth.Slope << " KiB a frame (limit "
              << heapSlopeLimit << "), median +" << heapGrowth.MedianIncrease << " KiB (limit "
              << heapIncreaseLimit << ")\n";
  }
  if (!glOk)
  {
    std::cout << "FAIL: the GL objects grow: " << glGrowth.Slope << " a frame (limit "
              << glSlopeLimit << "), last-quarter max " << glGrowth.LastQuarterMax
              << " (limit: first-half max " << glGrowth.FirstHalfMax << " + " << glMaxIncrease
              << ")\n";
  }
  if (grew)
  {
    return 1;
  }
  std::cout << "PASS: no growth after frame " << o.Warmup << "\n";
  return 0;
}
