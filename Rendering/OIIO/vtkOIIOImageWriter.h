/**
 * @class vtkOIIOImageWriter
 * @brief Writes a 2D vtkImageData to any image format OpenImageIO knows, chosen by extension.
 *
 * Input: a vtkImageData with one slice whose point scalars have 1 to 4 components of type
 * unsigned char, float or double. Channels are named Y, Y+A, RGB or RGBA. VTK stores row 0
 * at the bottom of the view; the file gets row 0 at the TOP (the writer flips), so any viewer
 * shows what the render window showed.
 *
 * Pixel values:
 * - float/double input is taken as normalised (1.0 = full intensity); unsigned char input
 *   is scaled by 1/255.
 * - PixelType Automatic (the default) writes float32 linear values to formats that keep
 *   floating point (OpenEXR, TIFF, HDR, FITS) and 8 bits elsewhere (PNG, JPEG, BMP, ...):
 *   value clamped to [0,1], then round(v * 255). unsigned char input therefore goes to a PNG
 *   unchanged. UInt8, UInt16 and Float32 force a type (a format that cannot store it gets
 *   OpenImageIO's closest one). NaN is written as 0 in integer formats. A format that
 *   stores fewer channels than given (JPEG has no alpha) drops the extra ones; one that
 *   refuses the channel count (HDR: RGB only) makes Write() fail.
 * - Alpha is written as it is, never (un)premultiplied: the attribute oiio:UnassociatedAlpha
 *   is set, so OpenImageIO does not divide the colour by alpha on the way to a PNG. Read such
 *   files with vtkOIIOImageReader (or OpenImageIO with the same configuration attribute) to
 *   get the values back unchanged.
 *
 * Metadata: every file gets the attribute Software = "hybridvr" (an attribute of that name
 * set by the caller wins). SetAttribute() adds named attributes, kept in the order first set,
 * e.g. "hybridvr:camera", "hybridvr:mapper", "hybridvr:window", "hybridvr:frame_ms".
 * Formats with arbitrary metadata (OpenEXR) store them typed (string, int, double). For the
 * others, numbers are written as text (PNG keeps text chunks) and, unless the caller sets
 * "ImageDescription" itself, all the caller's attributes are also packed into the
 * ImageDescription as the line "hybridvr-metadata-v1" followed by one "name=value" line each
 * (backslash, newline and carriage return escaped as \\, \n, \r); this is how TIFF and JPEG
 * keep them. vtkOIIOImageReader unpacks that description again.
 *
 * Safety: the image goes first to a hidden temporary file in the destination directory,
 * which is renamed onto FileName only once OpenImageIO has closed it without error, so a
 * partial file never exists under FileName (an existing file is replaced atomically). On any
 * error the temporary file is removed, Write() returns 0, vtkErrorMacro reports the problem
 * and GetErrorMessage() returns the same sentence: no file name, no input, empty input, a
 * scalar type or component count that is not supported, a 3D input, an extension that no
 * OpenImageIO plugin writes, a directory that does not exist or cannot be written to, a
 * format that refuses the image (message prefixed "OpenImageIO (<format>): ").
 *
 * @code
 * vtkNew<vtkOIIOImageWriter> writer;
 * writer->SetInputData(image);
 * writer->SetFileName("out.exr");
 * writer->SetAttribute("hybridvr:mapper", "hybrid");
 * writer->SetAttribute("hybridvr:frame_ms", 12.3);
 * if (!writer->Write()) { std::cerr << writer->GetErrorMessage() << "\n"; }
 * @endcode
 *
 * @sa vtkOIIOImageReader vtkOIIOImageCompare
 */

#ifndef vtkOIIOImageWriter_h
#define vtkOIIOImageWriter_h

#include "hybridvrIOOIIOModule.h" // for export macro
#include "vtkImageAlgorithm.h"

#include <memory> // for std::unique_ptr
#include <string> // for std::string

class HYBRIDVRIOOIIO_EXPORT vtkOIIOImageWriter : public vtkImageAlgorithm
{
public:
  static vtkOIIOImageWriter* New();
  vtkTypeMacro(vtkOIIOImageWriter, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** Pixel type of the file; see the class description. */
  enum PixelTypes
  {
    Automatic = 0,
    UInt8 = 1,
    UInt16 = 2,
    Float32 = 3
  };

  ///@{
  /**
   * Name of the file to write; its extension picks the format (.png, .exr, .tif, .jpg, ...).
   * Default: nullptr.
   */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /** Pixel type of the file, one of PixelTypes. Default: Automatic. */
  vtkSetClampMacro(PixelType, int, Automatic, Float32);
  vtkGetMacro(PixelType, int);
  void SetPixelTypeToAutomatic() { this->SetPixelType(Automatic); }
  void SetPixelTypeToUInt8() { this->SetPixelType(UInt8); }
  void SetPixelTypeToUInt16() { this->SetPixelType(UInt16); }
  void SetPixelTypeToFloat32() { this->SetPixelType(Float32); }
  ///@}

  ///@{
  /**
   * Sets a metadata attribute written with the image (replacing one of the same name).
   * A null or empty name is an error; a null string value removes the attribute.
   */
  void SetAttribute(const char* name, const char* value);
  void SetAttribute(const char* name, int value);
  void SetAttribute(const char* name, double value);
  ///@}

  /** Removes one attribute (no-op when it is not set). */
  void RemoveAttribute(const char* name);

  /** Removes every attribute set with SetAttribute(). */
  void RemoveAllAttributes();

  /** Number of attributes set with SetAttribute() (Software is not counted). */
  int GetNumberOfAttributes() const;

  /** Name of attribute i (0 <= i < GetNumberOfAttributes()), "" when out of range. */
  std::string GetAttributeName(int i) const;

  /** Value of an attribute as text (numbers in shortest round-trip form), "" when unset. */
  std::string GetAttributeValue(const char* name) const;

  /**
   * Brings the input up to date and writes it. Returns 1 on success, 0 on error (then
   * GetErrorMessage() says why and no file was created or changed).
   */
  int Write();

  /** Sentence describing the last error of Write(); "" after a success. */
  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }

  /** True when OpenImageIO has a writer for the extension of fileName. */
  static bool CanWriteFile(const char* fileName);

protected:
  vtkOIIOImageWriter();
  ~vtkOIIOImageWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /** Writes one image; sets ErrorMessage and returns false on failure. */
  bool WriteImage(vtkImageData* input);

  /** Records an error: sets ErrorMessage, reports it with vtkErrorMacro, returns false. */
  bool Fail(const std::string& message);

  char* FileName = nullptr;
  int PixelType = Automatic;
  std::string ErrorMessage;
  bool Executed = false;
  bool Succeeded = false;

private:
  vtkOIIOImageWriter(const vtkOIIOImageWriter&) = delete;
  void operator=(const vtkOIIOImageWriter&) = delete;

  class vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
};

#endif
