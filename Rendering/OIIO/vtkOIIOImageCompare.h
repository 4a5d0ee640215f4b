/**
 * @class vtkOIIOImageCompare
 * @brief Measures the difference between two images of equal size and channel count.
 *
 * Inputs are vtkImageData (one slice, 1 to 4 components of unsigned char, float or double)
 * or image files (read with vtkOIIOImageReader). Samples are normalised before comparing:
 * unsigned char 255 = 1.0; float and double as they are (files: OpenImageIO's
 * normalisation, 8-bit 255 = 1.0). With d = image - reference per sample:
 *
 * - RMSE = sqrt(mean of d^2 over all pixels and channels); per channel: over all pixels.
 * - MaxAbsError = max |d| (overall and per channel).
 * - PSNR = 10 log10(1 / MSE) dB with peak 1.0 (+inf for identical images).
 * - NumberOfPixelsAboveThreshold = pixels whose largest channel |d| is > Threshold.
 *
 * Samples that are equal (including equal infinities) differ by 0; a NaN against anything
 * else counts as a difference of 1.0, so NaN never hides a difference.
 *
 * The diff image (GetDiffImage(), WriteDiffImage()) is an opaque 3-channel float RGB image
 * meant to be looked at: min(1, DiffScale * |d|) per colour channel; for a 4-channel input
 * each colour channel shows max(|d colour|, |d alpha|), for 1-2 channels R=G=B is the largest
 * |d| of the pixel.
 *
 * A comparison that cannot be made (missing input, unreadable file, different sizes or
 * channel counts, unsupported type) returns 0, reports with vtkErrorMacro and leaves the
 * sentence in GetErrorMessage(); the metrics are then NaN.
 *
 * IsBlank() says whether an image shows anything at all. The project's regression check
 * (a test image against a baseline) is test-only code and is not here: it is
 * vtkHybridImageRegression in HybridVR::TestingRendering, built on this class.
 *
 * @code
 * vtkNew<vtkOIIOImageCompare> compare;
 * if (compare->CompareImages(image, reference))
 *   std::cout << compare->GetSummary() << "\n";  // RMSE=... max=... PSNR=... dB ...
 * @endcode
 *
 * @sa vtkOIIOImageReader vtkOIIOImageWriter
 */

#ifndef vtkOIIOImageCompare_h
#define vtkOIIOImageCompare_h

#include "hybridvrIOOIIOModule.h" // for export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // for the diff image

#include <string> // for std::string
#include <vector> // for per-channel metrics

class vtkImageData;

class HYBRIDVRIOOIIO_EXPORT vtkOIIOImageCompare : public vtkObject
{
public:
  static vtkOIIOImageCompare* New();
  vtkTypeMacro(vtkOIIOImageCompare, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Difference above which a pixel counts in GetNumberOfPixelsAboveThreshold() (largest
   * channel |d| of the pixel, normalised units). Default: 1/255, one 8-bit step, so PNG
   * rounding alone (at most half a step) never counts.
   */
  vtkSetMacro(Threshold, double);
  vtkGetMacro(Threshold, double);
  ///@}

  ///@{
  /** Factor applied to |d| in the diff image before clamping to 1. Default: 10. */
  vtkSetMacro(DiffScale, double);
  vtkGetMacro(DiffScale, double);
  ///@}

  /**
   * Compares two images. Returns 1 when the metrics were computed, 0 on error (the
   * metrics say nothing about similarity: check them against a tolerance).
   */
  int CompareImages(vtkImageData* image, vtkImageData* reference);

  /** Same as CompareImages() for two image files. */
  int CompareFiles(const char* imageFile, const char* referenceFile);

  ///@{
  /** Results of the last successful comparison (NaN / 0 after an error). */
  double GetRMSE() const { return this->RMSE; }
  double GetMaxAbsError() const { return this->MaxAbsError; }
  double GetPSNR() const { return this->PSNR; }
  double GetChannelRMSE(int channel) const;
  double GetChannelMaxAbsError(int channel) const;
  vtkIdType GetNumberOfPixelsAboveThreshold() const { return this->NumberOfPixelsAboveThreshold; }
  vtkIdType GetNumberOfPixels() const { return this->NumberOfPixels; }
  int GetNumberOfChannels() const { return this->NumberOfChannels; }
  int GetWidth() const { return this->Width; }
  int GetHeight() const { return this->Height; }
  ///@}

  /** One line with every metric, e.g. "RMSE=0.01 (R 0.01 G 0 B 0 A 0) max=0.2 ...". */
  std::string GetSummary() const;

  /** Sentence describing the last error; "" after a successful comparison. */
  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }

  /** The diff image of the last successful comparison (nullptr otherwise). */
  vtkImageData* GetDiffImage();

  /**
   * Writes the diff image with vtkOIIOImageWriter (format by extension). Returns 1 on
   * success, 0 when there is no diff image or writing failed (see GetErrorMessage()).
   */
  int WriteDiffImage(const char* fileName);

  /**
   * True when every pixel of image has the same colour: all components for 1 and 3
   * component images, alpha (the last component of 2 and 4 component images) ignored.
   * An image that cannot be read as 1-4 component unsigned char/float/double counts as
   * blank too.
   */
  static bool IsBlank(vtkImageData* image);

protected:
  vtkOIIOImageCompare();
  ~vtkOIIOImageCompare() override;

  void ResetResults();
  int Fail(const std::string& message);

  double Threshold;
  double DiffScale;
  double RMSE;
  double MaxAbsError;
  double PSNR;
  vtkIdType NumberOfPixelsAboveThreshold;
  vtkIdType NumberOfPixels;
  int NumberOfChannels;
  int Width;
  int Height;
  std::vector<double> ChannelRMSE;
  std::vector<double> ChannelMaxAbsError;
  std::string ErrorMessage;
  vtkSmartPointer<vtkImageData> DiffImage;

private:
  vtkOIIOImageCompare(const vtkOIIOImageCompare&) = delete;
  void operator=(const vtkOIIOImageCompare&) = delete;
};

#endif
