// Small helpers shared by the C++ tests of HybridVR::IOOIIO.
#ifndef TestOIIOHelpers_h
#define TestOIIOHelpers_h

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace oiiotest
{
inline int& Failures()
{
  static int failures = 0;
  return failures;
}

#define OIIO_CHECK(condition, message)                                                            \
  do                                                                                               \
  {                                                                                                \
    if (!(condition))                                                                              \
    {                                                                                              \
      std::cerr << __FILE__ << ":" << __LINE__ << ": CHECK FAILED: " #condition << ": "           \
                << message << std::endl;                                                           \
      ++oiiotest::Failures();                                                                      \
    }                                                                                              \
  } while (false)

#define OIIO_CHECK_NEAR(a, b, tol, message)                                                       \
  OIIO_CHECK(std::fabs(static_cast<double>(a) - static_cast<double>(b)) <= (tol),                 \
    message << " (got " << (a) << ", expected " << (b) << ")")

/** Counts ErrorEvents of an object (so expected errors are not printed) and keeps the last. */
class ErrorCatcher
{
public:
  explicit ErrorCatcher(vtkObject* object)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      auto* self = static_cast<ErrorCatcher*>(client);
      ++self->Count;
      self->Last = call ? static_cast<const char*>(call) : "";
    });
    object->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
  int Count = 0;
  std::string Last;
  void Reset()
  {
    this->Count = 0;
    this->Last.clear();
  }

private:
  vtkNew<vtkCallbackCommand> Command;
};

/** A w x h image whose point scalars are a float array filled by f(x, y, c) (y = VTK row). */
inline vtkSmartPointer<vtkImageData> MakeFloatImage(
  int w, int h, int nc, const std::function<float(int, int, int)>& f)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  vtkNew<vtkFloatArray> array;
  array->SetName("Pixels");
  array->SetNumberOfComponents(nc);
  array->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      for (int c = 0; c < nc; ++c)
      {
        array->SetTypedComponent(static_cast<vtkIdType>(y) * w + x, c, f(x, y, c));
      }
    }
  }
  image->GetPointData()->SetScalars(array);
  return image;
}

/** Sample (x, y, c) of the point scalars, as double. */
inline double Sample(vtkImageData* image, int x, int y, int c)
{
  int dims[3];
  image->GetDimensions(dims);
  return image->GetPointData()->GetScalars()->GetComponent(
    static_cast<vtkIdType>(y) * dims[0] + x, c);
}

/** A fresh, empty folder under $HYBRIDVR_TEMP_DIR (or the system temp dir). */
inline std::filesystem::path FreshDirectory(const std::string& name)
{
  const char* temp = std::getenv("HYBRIDVR_TEMP_DIR");
  std::filesystem::path dir =
    (temp && *temp) ? std::filesystem::path(temp) : std::filesystem::temp_directory_path();
  dir /= name;
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir);
  return dir;
}

/** Names of the files in a folder, hidden ones included. */
inline std::vector<std::string> ListDirectory(const std::filesystem::path& dir)
{
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

inline int Finish(const char* testName)
{
  if (Failures() == 0)
  {
    std::cout << testName << ": all checks passed" << std::endl;
    return EXIT_SUCCESS;
  }
  std::cerr << testName << ": " << Failures() << " check(s) failed" << std::endl;
  return EXIT_FAILURE;
}
} // namespace oiiotest

#endif
