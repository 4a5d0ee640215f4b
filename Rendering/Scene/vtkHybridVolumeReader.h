/**
 * @class   vtkHybridVolumeReader
 * @brief   reads a volume in any format a scene file takes, with VTK's reader for that format
 *
 * vtkHybridVolumeReader has one job: given a file name, pick the reader of its format, read the
 * image, and either return it or say in one line why not. The format is chosen by name
 * (case-insensitive), each handled by the VTK reader it is:
 *
 * | name | format | reader |
 * |---|---|---|
 * | `.vti` | VTK XML image data | vtkXMLImageDataReader |
 * | `.mhd`, `.mha` | MetaImage | vtkMetaImageReader |
 * | `.nii`, `.nii.gz` | NIfTI-1 | vtkNIFTIImageReader |
 * | `.nrrd`, `.nhdr` | NRRD | vtkNrrdReader |
 * | `.vtk` | legacy VTK structured points | vtkStructuredPointsReader |
 * | a folder | one DICOM series | vtkDICOMImageReader |
 *
 * The output is the reader's image as read (every array, its direction matrix). NIfTI's
 * scl_slope/scl_inter and DICOM's rescale slope/intercept are not applied to it: they are given
 * by GetRescaleSlope() and GetRescaleIntercept() (1 and 0 when the file has none, when the slope
 * is 0 or either is not finite).
 *
 * The errors of VTK's readers (their executives and XML parsers included) are caught by
 * observers and become the message; so does the first line that a reader's library prints on
 * std::cerr while it reads (MetaIO, NRRD), which std::cerr holds in a buffer meanwhile (the DICOM
 * parser's remarks about real-world files are ignored). Messages, all on one line:
 * `volume file not found: PATH`,
 * `unsupported volume format: PATH (supported: .vti, ...)`,
 * `cannot read volume PATH: REASON` (e.g. "not a NIfTI file", the reader's own error, "the
 * file holds no voxels"). PATH is the file name as given, without a trailing '/'.
 *
 * @sa vtkHybridScene
 */

#ifndef vtkHybridVolumeReader_h
#define vtkHybridVolumeReader_h

#include "hybridvrRenderingSceneModule.h" // For export macro
#include "vtkObject.h"
#include "vtkSmartPointer.h" // For ivars

#include <string> // For ivars

class vtkImageData;

class HYBRIDVRRENDERINGSCENE_EXPORT vtkHybridVolumeReader : public vtkObject
{
public:
  static vtkHybridVolumeReader* New();
  vtkTypeMacro(vtkHybridVolumeReader, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The file (or DICOM folder) to read. Default: none.
   */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  /**
   * Read the file. Return 1 on success (GetOutput() holds the image), else 0 and
   * GetErrorMessage() says why. Each call replaces what an earlier one read.
   */
  int Read();

  /**
   * The image of the last successful Read(); nullptr before one and after a failure.
   */
  vtkImageData* GetOutput();

  ///@{
  /**
   * The rescaling the file asks for (value * slope + intercept): NIfTI and DICOM only;
   * 1 and 0 otherwise.
   */
  double GetRescaleSlope() { return this->RescaleSlope; }
  double GetRescaleIntercept() { return this->RescaleIntercept; }
  ///@}

  /**
   * The format of the last file read (or tried): "VTK XML image data", "MetaImage", "NIfTI",
   * "NRRD", "legacy VTK structured points", "DICOM series"; "" when no format matched.
   */
  const char* GetFormatName() { return this->FormatName.c_str(); }

  /**
   * One line naming the problem of the last failed Read(); "" after a success.
   */
  const char* GetErrorMessage() { return this->ErrorMessage.c_str(); }

  /**
   * The names this reader takes, as error messages list them: "supported: .vti, .mhd, .mha,
   * .nii, .nii.gz, .nrrd, .nhdr, .vtk, or a folder of DICOM files".
   */
  static const char* GetSupportedFormats();

protected:
  vtkHybridVolumeReader();
  ~vtkHybridVolumeReader() override;

  char* FileName;
  vtkSmartPointer<vtkImageData> Output;
  double RescaleSlope;
  double RescaleIntercept;
  std::string FormatName;
  std::string ErrorMessage;

private:
  vtkHybridVolumeReader(const vtkHybridVolumeReader&) = delete;
  void operator=(const vtkHybridVolumeReader&) = delete;
};

#endif
