/**
 * @file vtkOIIOImageUtilities.h
 * @brief Private helpers shared by the classes of HybridVR::IOOIIO (not installed, not wrapped).
 *
 * Nothing here includes OpenImageIO: the helpers convert between vtkImageData and a plain
 * float buffer, the one pixel representation every class of the module works on.
 */

#ifndef vtkOIIOImageUtilities_h
#define vtkOIIOImageUtilities_h

#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkImageData;
class vtkObject;

namespace hybridvr_oiio
{

/**
 * A 2D image as normalised float samples, interleaved, in VTK's row order (row 0 = bottom).
 * Normalised means: unsigned char 255 is 1.0; float and double are taken as they are.
 */
struct FloatImage
{
  int Width = 0;
  int Height = 0;
  int Channels = 0;
  std::vector<float> Pixels;

  float At(int x, int y, int c) const
  {
    return this->Pixels[(static_cast<size_t>(y) * this->Width + x) * this->Channels + c];
  }
};

/**
 * Converts the point scalars of a 2D image (one slice) with 1 to 4 components of type
 * unsigned char, float or double into a FloatImage. Returns false, with a sentence in
 * `error`, for a null or empty image, an image without point scalars, an unsupported scalar
 * type, a component count outside 1..4 or an image with more than one slice.
 */
bool ToFloatImage(vtkImageData* image, FloatImage& out, std::string& error);

/**
 * Builds a vtkImageData (extent [0,w-1]x[0,h-1]x[0,0], spacing 1, origin 0) whose point
 * scalars are a vtkFloatArray named `arrayName` holding the samples of `image`.
 */
vtkSmartPointer<vtkImageData> ToImageData(const FloatImage& image, const char* arrayName);

/**
 * Adds a do-nothing observer for ErrorEvent and WarningEvent to `object`, so that its
 * vtkErrorMacro output is not printed (for helper objects whose errors the caller reports).
 */
void SilenceErrors(vtkObject* object);

/** Shortest text that reads back as the same double ("12.3", "0.1", "1e-07"). */
std::string FormatDouble(double value);

/** True when the file name has an extension OpenImageIO can write. */
bool HasWritableExtension(const std::string& fileName);

/** Lower-case extension with its dot (".png"), or "" when the name has none. */
std::string LowerExtension(const std::string& fileName);

/**
 * Escapes a metadata value for the packed "name=value" description used by formats that do
 * not store arbitrary metadata: backslash, newline and carriage return become \\, \n, \r.
 */
std::string EscapeMetadataValue(const std::string& value);

/** Reverses EscapeMetadataValue. */
std::string UnescapeMetadataValue(const std::string& value);

/** First line of a packed metadata description (see vtkOIIOImageWriter). */
constexpr const char* PackedMetadataHeader = "hybridvr-metadata-v1";

} // namespace hybridvr_oiio

#endif
// VTK-HeaderTest-Exclude: vtkOIIOImageUtilities.h
