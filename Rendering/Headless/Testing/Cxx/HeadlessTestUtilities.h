// Helpers shared by the headless-window tests: a scene with known pixel values (a colored
// background and a red square in parallel projection) and the checks of its image.
#ifndef HeadlessTestUtilities_h
#define HeadlessTestUtilities_h

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#define HEADLESS_SKIP_CODE 125

namespace headless_test
{
// A renderer showing a red unit square (-0.5..0.5 in x and y) on a background of the given
// color, opaque alpha, camera in parallel projection with the viewport spanning y in [-1, 1].
struct QuadScene
{
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkActor> Actor;

  explicit QuadScene(const double background[3])
  {
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(-0.5, -0.5, 0.0);
    points->InsertNextPoint(0.5, -0.5, 0.0);
    points->InsertNextPoint(0.5, 0.5, 0.0);
    points->InsertNextPoint(-0.5, 0.5, 0.0);
    vtkNew<vtkCellArray> polys;
    const vtkIdType quad[4] = { 0, 1, 2, 3 };
    polys->InsertNextCell(4, quad);
    vtkNew<vtkPolyData> square;
    square->SetPoints(points);
    square->SetPolys(polys);

    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(square);
    this->Actor->SetMapper(mapper);
    this->Actor->GetProperty()->SetColor(1.0, 0.0, 0.0);
    this->Actor->GetProperty()->SetLighting(false);

    this->Renderer->AddActor(this->Actor);
    this->Renderer->SetBackground(background[0], background[1], background[2]);
    this->Renderer->SetBackgroundAlpha(1.0);
    vtkCamera* camera = this->Renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetPosition(0.0, 0.0, 5.0);
    camera->SetFocalPoint(0.0, 0.0, 0.0);
    camera->SetViewUp(0.0, 1.0, 0.0);
    camera->SetParallelScale(1.0);
    camera->SetClippingRange(1.0, 10.0);
  }
};

inline bool Near(double a, double b, double tolerance)
{
  return std::fabs(a - b) <= tolerance;
}

// Reads the window back as float RGBA and checks the square's image: the center pixel red and
// opaque, a corner pixel the background, the number of red pixels that of a square half the
// window's height. front selects the front (display) or back (render) buffer.
inline bool CheckQuadImage(
  vtkRenderWindow* window, const double background[3], int front, std::string& why)
{
  const int* size = window->GetSize();
  const int width = size[0];
  const int height = size[1];
  vtkNew<vtkFloatArray> rgba;
  if (!window->GetRGBAPixelData(0, 0, width - 1, height - 1, front, rgba))
  {
    why = "GetRGBAPixelData failed";
    return false;
  }
  const vtkIdType expected = static_cast<vtkIdType>(width) * height;
  if (rgba->GetNumberOfComponents() != 4 || rgba->GetNumberOfTuples() != expected)
  {
    std::ostringstream out;
    out << "GetRGBAPixelData returned " << rgba->GetNumberOfTuples() << " tuples of "
        << rgba->GetNumberOfComponents() << " components, expected " << expected << " of 4";
    why = out.str();
    return false;
  }
  const float* data = rgba->GetPointer(0);
  auto pixel = [&](int x, int y) { return data + 4 * (static_cast<size_t>(y) * width + x); };
  const double tolerance = 2.0 / 255.0;

  const float* center = pixel(width / 2, height / 2);
  if (!Near(center[0], 1.0, tolerance) || !Near(center[1], 0.0, tolerance) ||
    !Near(center[2], 0.0, tolerance) || !Near(center[3], 1.0, tolerance))
  {
    std::ostringstream out;
    out << "center pixel is (" << center[0] << ", " << center[1] << ", " << center[2] << ", "
        << center[3] << "), expected (1, 0, 0, 1)";
    why = out.str();
    return false;
  }
  const float* corner = pixel(1, 1);
  if (!Near(corner[0], background[0], tolerance) || !Near(corner[1], background[1], tolerance) ||
    !Near(corner[2], background[2], tolerance) || !Near(corner[3], 1.0, tolerance))
  {
    std::ostringstream out;
    out << "corner pixel is (" << corner[0] << ", " << corner[1] << ", " << corner[2] << ", "
        << corner[3] << "), expected (" << background[0] << ", " << background[1] << ", "
        << background[2] << ", 1)";
    why = out.str();
    return false;
  }

  vtkIdType red = 0;
  for (vtkIdType i = 0; i < expected; ++i)
  {
    const float* p = data + 4 * i;
    if (p[0] > 0.9f && p[1] < 0.1f && p[2] < 0.1f)
    {
      ++red;
    }
  }
  // The square is half the window's height on a side.
  const double side = 0.5 * height;
  const double area = side * side;
  if (red < 0.85 * area || red > 1.15 * area + 4 * side)
  {
    std::ostringstream out;
    out << red << " red pixels, expected about " << area << " (a " << side << " px square)";
    why = out.str();
    return false;
  }

  // The 8-bit readback agrees.
  vtkNew<vtkUnsignedCharArray> rgb;
  window->GetPixelData(0, 0, width - 1, height - 1, front, rgb);
  if (rgb->GetNumberOfTuples() != expected || rgb->GetNumberOfComponents() != 3)
  {
    why = "GetPixelData returned the wrong number of values";
    return false;
  }
  const unsigned char* c =
    rgb->GetPointer(0) + 3 * (static_cast<size_t>(height / 2) * width + width / 2);
  if (c[0] < 253 || c[1] > 2 || c[2] > 2)
  {
    std::ostringstream out;
    out << "GetPixelData center pixel is (" << int(c[0]) << ", " << int(c[1]) << ", "
        << int(c[2]) << "), expected (255, 0, 0)";
    why = out.str();
    return false;
  }
  return true;
}

// Render and check; prints what was wrong.
inline bool RenderAndCheck(vtkRenderWindow* window, const double background[3], const char* what)
{
  window->Render();
  for (int front = 0; front <= 1; ++front)
  {
    std::string why;
    if (!CheckQuadImage(window, background, front, why))
    {
      std::fprintf(stderr, "FAIL: %s (%s buffer, %d x %d): %s\n", what, front ? "front" : "back",
        window->GetSize()[0], window->GetSize()[1], why.c_str());
      return false;
    }
  }
  std::printf("ok: %s (%d x %d)\n", what, window->GetSize()[0], window->GetSize()[1]);
  return true;
}
}

#endif
