/**
 * @class   vtkHybridGPUVolumeRayCastMapper
 * @brief   A vtkGPUVolumeRayCastMapper that renders through vtkHybridVolumeRayCastMapper,
 *          and through VTK's own OpenGL mapper for what the hybrid mapper cannot do.
 *
 * This is the class the hybridvr object factory (vtkHybridVolumeObjectFactory) creates for
 * vtkGPUVolumeRayCastMapper::New(), so that programs written against VTK's GPU mapper, and
 * vtkSmartVolumeMapper's GPU path, render with hybrid ray casting without a code change.
 * Callers keep using vtkGPUVolumeRayCastMapper's API; every frame the mapper
 *
 * 1. asks vtkHybridVolumeCompatibility whether the hybrid mapper can render the frame;
 * 2. if it can, copies the settings that matter to its internal vtkHybridVolumeRayCastMapper
 *    (input, scalar array, blend mode, cropping, clipping planes, jittering, the average
 *    intensity range, the sample distance) and lets it render;
 * 3. if it cannot, or the hybrid mapper fails (its error is caught, not printed), renders the
 *    frame with vtkOpenGLGPUVolumeRayCastMapper (the superclass), so that nothing renders
 *    black silently, and warns once with the reason (again only when the reason changes).
 *    A hybrid failure is not retried until the mapper, its input or the volume property is
 *    modified.
 *
 * The sample distance follows vtkOpenGLGPUVolumeRayCastMapper's rules: with
 * AutoAdjustSampleDistances (on by default) the smallest voxel spacing in world units; else
 * with LockSampleDistanceToInputSpacing vtkVolumeMapper's spacing-adjusted distance; else
 * SampleDistance. ImageSampleDistance applies as in vtkOpenGLGPUVolumeRayCastMapper when
 * AutoAdjustSampleDistances is off (a ray every ImageSampleDistance pixels, values below 1 taken
 * as 1); with it on, the rays thin out to fit the render time VTK allots to the volume, between
 * MinimumImageSampleDistance and MaximumImageSampleDistance (the hybrid mapper's
 * AutoAdjustImageSampleDistances): while an interactor turns the volume at the render
 * window's DesiredUpdateRate a frame may cast a ray every few pixels, and a still render (a
 * second or more allotted) casts them at the minimum distance, a ray every pixel by default.
 *
 * The hybrid mapper's own settings (SlabSteps, TileSize, AutoBalance, HolePrediction, ...)
 * and its frame statistics are reached through GetHybridMapper().
 *
 * When the environment variable HYBRIDVR_FRAME_LOG names a file, every frame appends one line
 * of JSON to it, GetFrameStatisticsJSON(); "%p" in the name becomes the process id (one file
 * per rank of a parallel run). It lets a user (and the tests) see which mapper rendered an
 * unmodified program's frames, and which piece of the data each process rendered.
 *
 * @sa vtkHybridVolumeObjectFactory vtkHybridVolumeCompatibility vtkHybridVolumeRayCastMapper
 */
#ifndef vtkHybridGPUVolumeRayCastMapper_h
#define vtkHybridGPUVolumeRayCastMapper_h

#include "hybridvrPluginVTKModule.h" // for export macro
#include "vtkNew.h"                  // for vtkNew
#include "vtkOpenGLGPUVolumeRayCastMapper.h"

#include <string> // for std::string

class vtkCallbackCommand;
class vtkHybridVolumeRayCastMapper;
class vtkImageData;

class HYBRIDVRPLUGINVTK_EXPORT vtkHybridGPUVolumeRayCastMapper
  : public vtkOpenGLGPUVolumeRayCastMapper
{
public:
  static vtkHybridGPUVolumeRayCastMapper* New();
  vtkTypeMacro(vtkHybridGPUVolumeRayCastMapper, vtkOpenGLGPUVolumeRayCastMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The mapper that renders when it can: its settings and statistics. Never null.
  vtkHybridVolumeRayCastMapper* GetHybridMapper();

  ///@{
  /**
   * Render with VTK's mapper always (the hybrid mapper is not asked, and no warning is given).
   * Default off; on is a way to compare both in one program.
   */
  vtkSetMacro(ForceFallback, bool);
  vtkGetMacro(ForceFallback, bool);
  vtkBooleanMacro(ForceFallback, bool);
  ///@}

  /// True when the hybrid mapper rendered the last frame.
  bool GetLastFrameWasHybrid() const { return this->LastFrameWasHybrid; }

  /**
   * Why VTK's mapper rendered the last frame ("" when the hybrid mapper did, or before the
   * first frame).
   */
  const char* GetFallbackReason() const { return this->FallbackReason.c_str(); }

  /// Number of warnings this mapper has given about falling back (one per new reason).
  int GetNumberOfFallbackWarnings() const { return this->NumberOfFallbackWarnings; }

  /**
   * The last frame as one JSON object: the hybrid mapper's statistics when it rendered, else
   * {"mapper": "vtk-gpu", "fallback": "<reason>"}; both with "input_extent", the extent of the
   * image data rendered (a piece's, in a distributed run), and "settings", the hybrid mapper's
   * SlabSteps, TileSize, AutoBalance, HolePrediction, SampleDistance, ImageSampleDistance,
   * ReconstructionFilter, its weight and CPUCompositing at the end of the frame.
   * "{}" before the first frame.
   */
  std::string GetFrameStatisticsJSON() const;

  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkHybridGPUVolumeRayCastMapper();
  ~vtkHybridGPUVolumeRayCastMapper() override;

  /// Called by vtkGPUVolumeRayCastMapper::Render once the input is validated.
  void GPURender(vtkRenderer* ren, vtkVolume* vol) override;

  /// Copies this mapper's settings to the hybrid mapper.
  void ConfigureHybrid(vtkVolume* vol);
  /// The sample distance vtkOpenGLGPUVolumeRayCastMapper would use for this input, in world units.
  double ComputeSampleDistance(vtkImageData* input, vtkVolume* vol);
  /// Keeps the reason, warns when it is new, writes the frame log.
  void FinishFrame(const std::string& reason);
  /// Modification time of what a hybrid failure depends on.
  vtkMTimeType GetStateTime(vtkVolume* vol);

  vtkNew<vtkHybridVolumeRayCastMapper> Hybrid;
  // The hybrid mapper reads its own vtkImageData, a shallow copy of this mapper's input (the
  // arrays are shared, nothing is copied), as vtkSmartVolumeMapper feeds its inner mappers: a
  // connection to this mapper's input port would be a reference the garbage collector does not
  // see (the hybrid mapper is a member, not a reported reference), and the input and its
  // producer then outlive every owner (found by LeakSanitizer).
  const vtkDataObject* CopiedInput = nullptr; // the input the copy was made from
  vtkMTimeType CopiedInputTime = 0;           // and its modification time then
  vtkNew<vtkCallbackCommand> ErrorCatcher;
  std::string HybridError; // the error the hybrid mapper reported during the last Render
  bool ForceFallback = false;
  bool LastFrameWasHybrid = false;
  bool Rendered = false;
  int LastInputExtent[6] = { 0, -1, 0, -1, 0, -1 };
  std::string FallbackReason;
  std::string WarnedReason;
  int NumberOfFallbackWarnings = 0;
  std::string FailureReason;   // a hybrid failure, remembered
  vtkMTimeType FailureTime = 0; // the state it happened in

private:
  static void CatchError(vtkObject* caller, unsigned long eventId, void* clientData, void* callData);

  vtkHybridGPUVolumeRayCastMapper(const vtkHybridGPUVolumeRayCastMapper&) = delete;
  void operator=(const vtkHybridGPUVolumeRayCastMapper&) = delete;
};

#endif
