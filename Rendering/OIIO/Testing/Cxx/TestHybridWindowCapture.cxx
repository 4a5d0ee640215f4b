// Tests vtkHybridWindowCapture with a plain vtkRenderWindow::New() (GLX) under an Xvfb that
// the test starts itself; prints "SKIP: no OpenGL window" and exits 125 when it cannot.
// Two renderers split the window: green bottom half, red top half. The capture must have the
// green half at VTK row 0, and the PNG written from it must have red at file row 0 (the top).
#include "TestOIIOHelpers.h"

#include "vtkHybridImageRegression.h"
#include "vtkHybridWindowCapture.h"
#include "vtkOIIOImageReader.h"
#include "vtkOIIOImageWriter.h"

#include "vtkRenderWindow.h"
#include "vtkRenderer.h"

#include <cerrno>
#include <csignal>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
constexpr int SkipCode = 125;

// Starts "Xvfb -displayfd" and waits for the display number it picks. Returns the pid, or -1.
pid_t StartXvfb(std::string& display)
{
  int fds[2];
  if (pipe(fds) != 0)
  {
    return -1;
  }
  const pid_t pid = fork();
  if (pid < 0)
  {
    return -1;
  }
  if (pid == 0)
  {
    close(fds[0]);
    prctl(PR_SET_PDEATHSIG, SIGTERM); // no stray Xvfb if the test dies
    const int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0)
    {
      dup2(devnull, STDOUT_FILENO);
      dup2(devnull, STDERR_FILENO);
    }
    const std::string fd = std::to_string(fds[1]);
    execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "320x240x24", "-nolisten",
      "tcp", "-noreset", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  std::string number;
  pollfd pfd{ fds[0], POLLIN, 0 };
  for (int waited = 0; waited < 100; ++waited) // up to 10 s
  {
    if (poll(&pfd, 1, 100) > 0)
    {
      char buffer[32];
      const ssize_t n = read(fds[0], buffer, sizeof(buffer));
      if (n <= 0)
      {
        break;
      }
      number.append(buffer, static_cast<size_t>(n));
      if (number.find('\n') != std::string::npos)
      {
        break;
      }
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid)
    {
      close(fds[0]);
      return -1; // Xvfb exited
    }
  }
  close(fds[0]);
  while (!number.empty() && (number.back() == '\n' || number.back() == ' '))
  {
    number.pop_back();
  }
  if (number.empty())
  {
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
    return -1;
  }
  display = ":" + number;
  return pid;
}

void StopXvfb(pid_t pid)
{
  if (pid > 0)
  {
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
  }
}

int RunCapture()
{
  vtkNew<vtkRenderWindow> window;
  window->SetSize(64, 48);
  window->SetMultiSamples(0);
  window->SetAlphaBitPlanes(1);
  vtkNew<vtkRenderer> bottom;
  bottom->SetViewport(0.0, 0.0, 1.0, 0.5);
  bottom->SetBackground(0.0, 1.0, 0.0);
  bottom->SetBackgroundAlpha(1.0); // opaque, so the PNG is visible in any viewer
  vtkNew<vtkRenderer> top;
  top->SetViewport(0.0, 0.5, 1.0, 1.0);
  top->SetBackground(1.0, 0.0, 0.0);
  top->SetBackgroundAlpha(0.5);
  window->AddRenderer(bottom);
  window->AddRenderer(top);
  window->Render();
  std::cout << "window: " << window->GetClassName() << "\n";

  for (bool front : { true, false })
  {
    vtkNew<vtkHybridWindowCapture> capture;
    capture->SetRenderWindow(window);
    capture->SetReadFrontBuffer(front);
    OIIO_CHECK(capture->Capture() == 1, capture->GetErrorMessage());
    vtkImageData* image = capture->GetOutput();
    int dims[3];
    image->GetDimensions(dims);
    OIIO_CHECK(dims[0] == 64 && dims[1] == 48 && dims[2] == 1,
      "capture size " << dims[0] << "x" << dims[1]);
    vtkDataArray* scalars = image->GetPointData()->GetScalars();
    OIIO_CHECK(scalars && scalars->GetDataType() == VTK_FLOAT &&
        scalars->GetNumberOfComponents() == 4,
      "capture scalars");
    if (dims[0] != 64 || dims[1] != 48 || !scalars)
    {
      continue;
    }
    const char* which = front ? "front: " : "back: ";
    // VTK row 5 is in the bottom (green) half, row 40 in the top (red) half.
    OIIO_CHECK_NEAR(oiiotest::Sample(image, 10, 5, 0), 0.0, 1e-6, which << "bottom R");
    OIIO_CHECK_NEAR(oiiotest::Sample(image, 10, 5, 1), 1.0, 1e-6, which << "bottom G");
    OIIO_CHECK_NEAR(oiiotest::Sample(image, 10, 40, 0), 1.0, 1e-6, which << "top R");
    OIIO_CHECK_NEAR(oiiotest::Sample(image, 10, 40, 1), 0.0, 1e-6, which << "top G");
    OIIO_CHECK_NEAR(oiiotest::Sample(image, 10, 5, 3), 1.0, 1e-6, which << "bottom A");
    OIIO_CHECK_NEAR(oiiotest::Sample(image, 10, 40, 3), 0.5, 1.0 / 255.0, which << "top A");

    if (front)
    {
      // Written: the file's first row is the top of the view (red).
      const fs::path dir = oiiotest::FreshDirectory("TestHybridWindowCapture");
      const fs::path file = dir / "capture.png";
      vtkNew<vtkOIIOImageWriter> writer;
      writer->SetInputData(image);
      writer->SetFileName(file.string().c_str());
      writer->SetAttribute("hybridvr:window", window->GetClassName());
      OIIO_CHECK(writer->Write() == 1, writer->GetErrorMessage());
      vtkNew<vtkOIIOImageReader> reader;
      reader->SetFileName(file.string().c_str());
      reader->Update();
      vtkImageData* back = reader->GetOutput();
      // Reader row 47 = file row 0 = top.
      OIIO_CHECK_NEAR(oiiotest::Sample(back, 10, 47, 0), 1.0, 1e-6, "file top row is red");
      OIIO_CHECK_NEAR(oiiotest::Sample(back, 10, 0, 1), 1.0, 1e-6, "file bottom row is green");

      // And the project's regression check on a real capture (baseline committed).
      if (std::getenv("HYBRIDVR_BASELINE_DIR"))
      {
        std::string report;
        vtkNew<vtkHybridImageRegression> regression;
        OIIO_CHECK(regression->Run(image, "TestHybridWindowCapture", 0.0) == 1,
          regression->GetReport());
        std::cout << regression->GetReport() << "\n";
      }
    }
  }
  return oiiotest::Finish("TestHybridWindowCapture");
}
}

int TestHybridWindowCapture(int, char*[])
{
  // Without a window, the capture fails cleanly.
  {
    vtkNew<vtkHybridWindowCapture> capture;
    oiiotest::ErrorCatcher errors(capture);
    OIIO_CHECK(capture->Capture() == 0, "capture without a window succeeded");
    OIIO_CHECK(std::string(capture->GetErrorMessage()).find("no render window") != std::string::npos,
      "message: " << capture->GetErrorMessage());
  }

  std::string display;
  const pid_t xvfb = StartXvfb(display);
  if (xvfb < 0)
  {
    std::cout << "SKIP: no OpenGL window (could not start Xvfb)" << std::endl;
    return SkipCode;
  }
  setenv("DISPLAY", display.c_str(), 1);
  std::cout << "Xvfb on DISPLAY=" << display << "\n";
  const int result = RunCapture();
  StopXvfb(xvfb);
  return result;
}

int main(int argc, char* argv[])
{
  return TestHybridWindowCapture(argc, argv);
}
