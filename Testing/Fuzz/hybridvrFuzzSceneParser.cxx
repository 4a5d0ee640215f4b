// libFuzzer target: scene-file text -> vtkHybridSceneParser::Parse (README.md in this folder).
// Beyond "no crash, no sanitizer report", it checks what the parser promises: a failure is one
// non-empty line, a success is a description that obeys the scene format's rules.

#include "vtkHybridSceneParser.h"

#include "vtkNew.h"
#include "vtkObject.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace
{
void Require(bool condition, const char* what, const std::string& detail)
{
  if (!condition)
  {
    std::fprintf(stderr, "hybridvrFuzzSceneParser: broken promise: %s [%s]\n", what,
      detail.substr(0, 300).c_str());
    std::abort();
  }
}

bool Finite3(const double v[3])
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  vtkObject::GlobalWarningDisplayOff();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string text(reinterpret_cast<const char*>(data), size);
  vtkNew<vtkHybridSceneParser> parser;
  const int ok = parser->Parse(text);
  const std::string message = parser->GetErrorMessage();
  if (!ok)
  {
    Require(!message.empty(), "a failure has a message", text);
    Require(message.find('\n') == std::string::npos, "the message is one line", message);
    Require(parser->GetDescription().VolumeFile.empty(), "a failure leaves the defaults", message);
    return 0;
  }
  const vtkHybridSceneDescription& d = parser->GetDescription();
  Require(message.empty(), "a success has no message", message);
  Require(!d.VolumeFile.empty(), "volume.file is required", text);
  Require(d.Width >= 1 && d.Width <= 16384 && d.Height >= 1 && d.Height <= 16384,
    "image size in range", text);
  Require(std::isfinite(d.SampleDistance) && d.SampleDistance > 0.0, "sample distance > 0", text);
  Require(d.SlabSteps >= 1, "slab steps >= 1", text);
  Require(static_cast<long long>(d.Width) * d.Height <= (1LL << 26), "at most 2^26 pixels", text);
  Require(d.ViewAngle >= 1e-8 && d.ViewAngle <= 179.0, "view angle in range", text);
  Require(d.ParallelScale >= 1e-18 && d.ParallelScale <= 1e18, "parallel scale in range", text);
  Require(Finite3(d.Position) && Finite3(d.FocalPoint) && Finite3(d.ViewUp), "finite camera", text);
  for (int i = 0; i < 3; ++i)
  {
    Require(std::fabs(d.Position[i]) <= 1e18 && std::fabs(d.FocalPoint[i]) <= 1e18,
      "camera coordinates in range", text);
  }
  Require(d.ViewUp[0] != 0.0 || d.ViewUp[1] != 0.0 || d.ViewUp[2] != 0.0, "view up not 0", text);
  for (size_t i = 1; i < d.Color.size(); ++i)
  {
    Require(d.Color[i][0] > d.Color[i - 1][0], "color points increasing", text);
  }
  for (size_t i = 1; i < d.Opacity.size(); ++i)
  {
    Require(d.Opacity[i][0] > d.Opacity[i - 1][0], "opacity points increasing", text);
  }
  return 0;
}
