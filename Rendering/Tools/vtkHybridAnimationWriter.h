/**
 * @class   vtkHybridAnimationWriter
 * @brief   frames to an animation file: an animated GIF through OpenImageIO, or MP4 through
 *          the ffmpeg program where one is installed
 *
 * vtkHybridAnimationWriter has one job: collect frames (RGBA or RGB images as the captures
 * give them, row 0 at the bottom) and write them as one animation, atomically: the file goes
 * to a hidden temporary name in its folder and is renamed at the end, so a failure leaves no
 * file (and an existing one untouched).
 *
 * @code{.cpp}
 * vtkNew<vtkHybridAnimationWriter> movie;
 * movie->SetFileName("orbit.gif");
 * movie->SetFramesPerSecond(12);
 * for (...) { window->Render(); capture->Capture(); movie->AddFrame(capture->GetOutput()); }
 * if (!movie->Write()) { std::cerr << movie->GetErrorMessage() << "\n"; }
 * @endcode
 *
 * Frames are kept as 8-bit RGB (the volume over the background; alpha is dropped: neither GIF
 * nor MP4 keep a soft one), value v as round(clamp(v, 0, 1) * 255) for float input. Every frame
 * must have the size of the first. `.gif`: OpenImageIO's GIF writer, one subimage per frame,
 * looping forever. `.mp4`: `ffmpeg` (found on PATH) encodes H.264 (yuv420p; an odd width or
 * height is padded by one pixel); without it Write() fails saying so.
 *
 * @sa vtkHybridImageFormats vtkOIIOImageWriter
 */

#ifndef vtkHybridAnimationWriter_h
#define vtkHybridAnimationWriter_h

#include "hybridvrRenderingToolsModule.h" // For export macro
#include "vtkObject.h"

#include <string> // For ivars
#include <vector> // For ivars

class vtkImageData;

class HYBRIDVRRENDERINGTOOLS_EXPORT vtkHybridAnimationWriter : public vtkObject
{
public:
  static vtkHybridAnimationWriter* New();
  vtkTypeMacro(vtkHybridAnimationWriter, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The file to write, .gif or .mp4. Default: none.
   */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /**
   * Frames per second, in (0, 100]. Default: 10. Write() refuses other values.
   */
  vtkSetMacro(FramesPerSecond, double);
  vtkGetMacro(FramesPerSecond, double);
  ///@}

  /**
   * Add a frame (copied). Return 1, or 0 with GetErrorMessage() for an image without 3- or
   * 4-component point scalars, of another size than the first frame, or more than one slice.
   */
  int AddFrame(vtkImageData* image);

  /**
   * The frames added since the last RemoveAllFrames().
   */
  int GetNumberOfFrames() { return static_cast<int>(this->Frames.size()); }
  void RemoveAllFrames();

  /**
   * Write the frames. Return 1 on success, else 0 with GetErrorMessage() (no file name, a
   * format that is no animation here, no frames, a bad frame rate, a folder that does not exist
   * or cannot be written, the encoder's error).
   */
  int Write();

  /**
   * One line naming the problem of the last failed call; "" after a success.
   */
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

protected:
  vtkHybridAnimationWriter();
  ~vtkHybridAnimationWriter() override;

  bool Fail(const std::string& message);
  bool WriteGIF(const std::string& path);
  bool WriteMP4(const std::string& path);

  char* FileName;
  double FramesPerSecond;
  int Width;
  int Height;
  std::vector<std::vector<unsigned char>> Frames; // RGB, row 0 = top
  std::string ErrorMessage;

private:
  vtkHybridAnimationWriter(const vtkHybridAnimationWriter&) = delete;
  void operator=(const vtkHybridAnimationWriter&) = delete;
};

#endif
