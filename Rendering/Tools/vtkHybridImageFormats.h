/**
 * @class   vtkHybridImageFormats
 * @brief   which image formats OpenImageIO writes here, and what each keeps (float, alpha,
 *          several frames)
 *
 * vtkHybridImageFormats answers, by file name, the questions a program asks before it renders
 * anything, so that a bad name fails at once and nothing is written: can the file be written,
 * does its format keep float values (then render into a float target), does it keep an alpha
 * channel (else the image is written as RGB, the volume over the background), does it hold an
 * animation. Every method is static.
 *
 * Writable: every format OpenImageIO's build has a writer for (Debian 12: OpenEXR, TIFF, PNG,
 * JPEG, JPEG 2000, BMP, GIF, HDR, ICO, IFF, PNM, RLA, SGI, Targa, WebP, HEIF/AVIF, DPX, FITS),
 * except those that are not image files of a picture: "null" (writes nothing), "term" (prints to
 * the terminal), "zfile" (one depth channel).
 *
 * Float: OpenEXR, TIFF, HDR and FITS (vtkOIIOImageWriter writes float32 to these).
 * Alpha: what OpenImageIO's writer supports, except GIF (one bit of transparency would cut the
 * volume's soft edges) and formats that refuse four channels (PNM, HDR).
 * Animation: GIF (OpenImageIO writes its frames as subimages) and, through an ffmpeg program
 * where one is installed, MP4 (vtkHybridAnimationWriter).
 *
 * @sa vtkOIIOImageWriter vtkHybridAnimationWriter
 */

#ifndef vtkHybridImageFormats_h
#define vtkHybridImageFormats_h

#include "hybridvrRenderingToolsModule.h" // For export macro
#include "vtkObject.h"
#include "vtkWrappingHints.h" // For VTK_NEWINSTANCE

#include <string> // For the answers

class vtkImageData;

class HYBRIDVRRENDERINGTOOLS_EXPORT vtkHybridImageFormats : public vtkObject
{
public:
  static vtkHybridImageFormats* New();
  vtkTypeMacro(vtkHybridImageFormats, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * "" when an image (one frame) can be written under that name, else one line saying why and
   * what to do, e.g. `no image format writes ".psd" files here (use one of .bmp, .exr, ...)`.
   */
  static std::string CheckImageFileName(const char* fileName);

  /**
   * The same for an animation: "" for .gif, and for .mp4 where an ffmpeg program is found on
   * PATH; else one line (`.mp4 needs the ffmpeg program (Debian: apt-get install ffmpeg)`).
   */
  static std::string CheckAnimationFileName(const char* fileName);

  ///@{
  /**
   * The answers for a file name (false for one that CheckImageFileName() refuses):
   * OpenImageIO's format name ("openexr", "png", ...; "" when none), whether the format keeps
   * float values, an alpha channel.
   */
  static std::string GetFormatName(const char* fileName);
  static bool KeepsFloat(const char* fileName);
  static bool KeepsAlpha(const char* fileName);
  ///@}

  /**
   * The writable extensions, comma separated, sorted (".bmp, .dpx, .exr, ...").
   */
  static std::string GetWritableExtensions();

  /**
   * The image to hand to vtkOIIOImageWriter for that file: `rgba` itself (a new reference)
   * when the format keeps alpha, else a new image of its first three components. nullptr for
   * an image without 4-component point scalars. The caller owns the result.
   */
  VTK_NEWINSTANCE
  static vtkImageData* NewImageForFile(vtkImageData* rgba, const char* fileName);

  /**
   * The full path of an executable found on PATH ("" when none), e.g. FindProgram("ffmpeg").
   */
  static std::string FindProgram(const char* name);

protected:
  vtkHybridImageFormats() = default;
  ~vtkHybridImageFormats() override = default;

private:
  vtkHybridImageFormats(const vtkHybridImageFormats&) = delete;
  void operator=(const vtkHybridImageFormats&) = delete;
};

#endif
