/**
 * @class   vtkHybridImageVolumeRepresentation
 * @brief   ParaView's volume representation of image data, drawn by hybrid ray casting.
 *
 * The "Hybrid Ray Cast" representation type of the HybridRayCast plugin. Everything is
 * vtkImageVolumeRepresentation's (transfer functions, array selection, cropping, data delivery,
 * ordered compositing in parallel); only the mapper differs: a
 * vtkHybridGPUVolumeRayCastMapper, which renders through vtkHybridVolumeRayCastMapper and lets
 * VTK's vtkOpenGLGPUVolumeRayCastMapper render what the hybrid mapper cannot (with one warning
 * saying why). Unlike ParaView's default mapper it takes no partitioned datasets (the
 * superclass warns).
 *
 * In a distributed run every rank renders the piece it holds, after the superclass has cropped
 * the piece's ghost cells away, and ParaView composites the premultiplied RGBA images in
 * visibility order.
 *
 * The hybrid mapper's settings are forwarded (advanced properties in the GUI); the last
 * frame's statistics are an information property (JSON text) for Python:
 * @code{.py}
 * display.SetRepresentationType("Hybrid Ray Cast")
 * display.SlabSteps = 16
 * Render()
 * display.UpdatePropertyInformation()
 * stats = json.loads(display.GetProperty("HybridFrameStatistics").GetElement(0))
 * @endcode
 */
#ifndef vtkHybridImageVolumeRepresentation_h
#define vtkHybridImageVolumeRepresentation_h

#include "hybridvrParaViewRepresentationModule.h" // for export macro
#include "vtkImageVolumeRepresentation.h"
#include "vtkNew.h" // for vtkNew

#include <string> // for std::string

class vtkHybridGPUVolumeRayCastMapper;

class HYBRIDVRPARAVIEWREPRESENTATION_EXPORT vtkHybridImageVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkHybridImageVolumeRepresentation* New();
  vtkTypeMacro(vtkHybridImageVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Forwarded to vtkHybridVolumeRayCastMapper (defaults are the mapper's: 32, 64, off, on).
  void SetSlabSteps(int steps);
  int GetSlabSteps();
  void SetTileSize(int size);
  int GetTileSize();
  void SetAutoBalance(bool on);
  bool GetAutoBalance();
  void SetHolePrediction(bool on);
  bool GetHolePrediction();
  void SetAdaptiveStages(bool on);
  bool GetAdaptiveStages();
  /// vtkHybridVolumeRayCastMapper::ReconstructionFilterModes (default off).
  void SetReconstructionFilter(int mode);
  int GetReconstructionFilter();
  /// The weight of the fixed reconstruction filter, in [0, 1/3] (default 0.25).
  void SetReconstructionFilterWeight(double weight);
  double GetReconstructionFilterWeight();
  /// vtkHybridVolumeRayCastMapper::CPUCompositingModes (default automatic).
  void SetCPUCompositing(int mode);
  int GetCPUCompositing();
  ///@}

  /**
   * The last frame on this process as JSON: the hybrid mapper's statistics, or
   * {"mapper": "vtk-gpu", "fallback": "<reason>"} when VTK's mapper drew it; "{}" before the
   * first frame.
   */
  const char* GetFrameStatisticsJSON();

  /// The mapper (the representation's VolumeMapper).
  vtkHybridGPUVolumeRayCastMapper* GetHybridVolumeMapper();

protected:
  vtkHybridImageVolumeRepresentation();
  ~vtkHybridImageVolumeRepresentation() override;

  vtkNew<vtkHybridGPUVolumeRayCastMapper> HybridVolumeMapper;
  std::string FrameStatistics;

private:
  vtkHybridImageVolumeRepresentation(const vtkHybridImageVolumeRepresentation&) = delete;
  void operator=(const vtkHybridImageVolumeRepresentation&) = delete;
};

#endif
