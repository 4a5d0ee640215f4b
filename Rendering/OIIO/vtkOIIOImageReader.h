/**
 * @class vtkOIIOImageReader
 * @brief Reads any image OpenImageIO knows into a float vtkImageData.
 *
 * The output has one point scalar array "Pixels" (vtkFloatArray) with as many components as
 * the file has channels (first subimage, first MIP level), in the file's channel order.
 * Values are normalised the OpenImageIO way: 8-bit 255 and 16-bit 65535 read as 1.0, float
 * files as they are. Alpha is returned as stored (the reader asks OpenImageIO not to
 * premultiply colour by alpha), so a file from vtkOIIOImageWriter reads back unchanged.
 * The file's row 0 (top of the view) becomes the last VTK row: the output has VTK's
 * convention, row 0 = bottom. Extent [0,w-1]x[0,h-1]x[0,0], spacing 1, origin 0.
 *
 * The file's attributes (metadata) are available after UpdateInformation() or Update(),
 * as text. A packed "hybridvr-metadata-v1" ImageDescription written by vtkOIIOImageWriter
 * for formats without arbitrary metadata (TIFF, JPEG, ...) is unpacked into separate
 * attributes (attributes already stored under the same name win).
 *
 * Errors (no file name, missing or unreadable file, a format OpenImageIO does not know) are
 * reported with vtkErrorMacro, kept in GetErrorMessage() ("" after a good read), and set
 * GetErrorCode() to a vtkErrorCode value; the output is then an empty image.
 *
 * @code
 * vtkNew<vtkOIIOImageReader> reader;
 * reader->SetFileName("baseline.png");
 * reader->Update();
 * if (*reader->GetErrorMessage()) { ... }
 * vtkImageData* image = reader->GetOutput();
 * @endcode
 *
 * @sa vtkOIIOImageWriter
 */

#ifndef vtkOIIOImageReader_h
#define vtkOIIOImageReader_h

#include "hybridvrIOOIIOModule.h" // for export macro
#include "vtkImageAlgorithm.h"

#include <memory> // for std::unique_ptr
#include <string> // for std::string

class HYBRIDVRIOOIIO_EXPORT vtkOIIOImageReader : public vtkImageAlgorithm
{
public:
  static vtkOIIOImageReader* New();
  vtkTypeMacro(vtkOIIOImageReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Name of the file to read. Default: nullptr. */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  /** True when OpenImageIO can open fileName as an image (reads its header). */
  static bool CanReadFile(const char* fileName);

  /** Sentence describing the last error; "" after a good read. */
  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }

  ///@{
  /** What the last read found in the file (valid after UpdateInformation()). */
  int GetWidth() const { return this->Width; }
  int GetHeight() const { return this->Height; }
  int GetNumberOfChannels() const { return this->NumberOfChannels; }
  std::string GetChannelName(int channel) const;
  /** OpenImageIO's format name: "png", "openexr", "tiff", ... */
  std::string GetFormatName() const;
  /** OpenImageIO's name of the stored sample type: "uint8", "uint16", "half", "float", ... */
  std::string GetFileDataType() const;
  ///@}

  ///@{
  /** The file's attributes as text, by index or by name ("" when absent). */
  int GetNumberOfAttributes() const;
  std::string GetAttributeName(int i) const;
  std::string GetAttribute(const char* name) const;
  bool HasAttribute(const char* name) const;
  ///@}

protected:
  vtkOIIOImageReader();
  ~vtkOIIOImageReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /** Reads the header into the members; false (and ErrorMessage) on failure. */
  bool ReadHeader();
  void Fail(const std::string& message, unsigned long errorCode);

  char* FileName = nullptr;
  std::string ErrorMessage;
  int Width = 0;
  int Height = 0;
  int NumberOfChannels = 0;

private:
  vtkOIIOImageReader(const vtkOIIOImageReader&) = delete;
  void operator=(const vtkOIIOImageReader&) = delete;

  class vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
};

#endif
