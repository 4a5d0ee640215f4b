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
 * Before a reader opens anything, the path is checked: it must be a regular file (a folder for
 * DICOM), symbolic links followed, and so must the data files that a .nhdr or .mhd header names;
 * a device (/dev/zero), a FIFO or a socket is refused without being opened (`cannot read volume
 * PATH: not a regular file (a FIFO)`), and so is a DICOM folder that holds one. Then the
 * reader's information pass (UpdateInformation: the header only) gives the extent and the
 * arrays; their size in bytes (voxels x components x bytes per value, every point and cell array)
 * must be at most GetMaximumVolumeBytes(), or the volume is refused before a voxel is
 * allocated: `cannot read volume PATH: its 100000 x 100000 x 100000 voxels of 1 byte need
 * 909.5 TiB, more than the volume size limit of 11.7 GiB (half of this machine's memory)`.
 * Within the limit, the allocation is tried first (VTK's image readers corrupt the heap when
 * theirs fails): `cannot read volume PATH: not enough memory to read it: its arrays need ...`;
 * should one fail all the same, `cannot read volume PATH: out of memory while reading it ...`.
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

  ///@{
  /**
   * The largest volume Read() accepts, in bytes of the file's arrays as its header declares them
   * (voxels x components x bytes per value, every point and cell array). Default:
   * GetDefaultMaximumVolumeBytes().
   */
  vtkSetClampMacro(MaximumVolumeBytes, vtkTypeInt64, 1, VTK_TYPE_INT64_MAX);
  vtkGetMacro(MaximumVolumeBytes, vtkTypeInt64);
  ///@}

  /**
   * Half of the memory this process may use: the machine's physical memory, or the address-space
   * or data-segment limit (setrlimit) when lower. The other half is for the copies that come
   * after reading (rescaling, the mapper's textures).
   */
  static vtkTypeInt64 GetDefaultMaximumVolumeBytes();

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
  vtkTypeInt64 MaximumVolumeBytes;
  std::string FormatName;
  std::string ErrorMessage;

private:
  vtkHybridVolumeReader(const vtkHybridVolumeReader&) = delete;
  void operator=(const vtkHybridVolumeReader&) = delete;
};

#endif
