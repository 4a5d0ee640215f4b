/**
 * @class   vtkHybridTileScheduler
 * @brief   Steps 1 to 3 of the hybrid frame over the image's tiles: the CPU/GPU overlap.
 *
 * The screen rectangle the volume covers is cut into square tiles of TileSize pixels (or one
 * tile for the whole rectangle). For tile i the scheduler determines the rays on the CPU
 * (vtkHybridRayGenerator, parallel over rows), hands them to the GPU (upload and slab pass,
 * flushed and fenced: vtkHybridRayCastPasses::DrawSlab), and, while the GPU works on tile i, the
 * CPU predicts the holes of tile i - 1 (vtkHybridHolePredictor) and goes on with the rays of
 * tile i + 1. Before submitting tile i it asks the fence of tile i - 1 whether the GPU had
 * already finished: the count of such tiles says the GPU waited for the CPU (CPU-bound
 * frames), the rest that the CPU work was hidden behind GPU work. All GL calls happen on the
 * calling (context) thread; the worker threads of vtkSMPTools only fill CPU buffers.
 *
 * With a CPU compositor set (SetCPUCompositor), a tile's rays are composited on the CPU
 * instead, and their colours written into the resolved ray state; no slab pass runs.
 *
 * A tile that no ray enters is not drawn. The tiles (their rays, segments, holes and
 * predictions) stay available until the next Run for the hole-filling pass.
 */
#ifndef vtkHybridTileScheduler_h
#define vtkHybridTileScheduler_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridRayTile.h"                    // for vtkHybridRayTile
#include "vtkObject.h"

#include <string> // for std::string
#include <vector> // for std::vector

class vtkHybridCPUCompositor;
class vtkHybridHolePredictor;
class vtkHybridRayCastPasses;
class vtkHybridRayGenerator;
class vtkOpenGLRenderWindow;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridTileScheduler : public vtkObject
{
public:
  static vtkHybridTileScheduler* New();
  vtkTypeMacro(vtkHybridTileScheduler, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// What one run did.
  struct Result
  {
    double RayDeterminationMs = 0.0; ///< CPU: rays of every tile
    double SlabMs = 0.0;             ///< CPU time to upload and submit the slab passes
    double HolePredictionMs = 0.0;   ///< CPU: hole prediction
    double SynchronizeMs = 0.0;      ///< waiting for the GPU after each slab (synchronize only)
    double CPUCompositingMs = 0.0;   ///< CPU: compositing and writing the tiles' colours
    double CPUSamples = 0.0;         ///< samples the CPU compositor took
    int Tiles = 0;
    int TilesDrawn = 0;
    int GPUIdleTiles = 0; ///< tiles whose predecessor the GPU had finished before their submission
    long long PredictedSaturated = 0;
    bool Predicted = false; ///< prediction ran on some tile
  };

  /**
   * Run steps 1-3 over `rect` (x0, y0, x1, y1) of the viewport. `tileSize` <= 0: one tile.
   * `predict`: run hole prediction. `synchronize`: wait for each slab (real GPU stage times).
   * Returns false with GetError() when a GPU pass failed.
   */
  bool Run(vtkOpenGLRenderWindow* win, vtkHybridRayGenerator* generator,
    vtkHybridHolePredictor* predictor, vtkHybridRayCastPasses* passes, const int rect[4],
    int tileSize, bool predict, bool synchronize, Result& result);

  /**
   * Tiles without hole candidates blend straight into the window (composite blend only, when
   * nothing reads the ray state back). Default off. The viewport's origin in the window.
   * `allTiles`: every tile is drawn so, hole candidates or not (a frame whose rays end in the
   * slab by construction: the passes resolve them into the state, see
   * vtkHybridRayCastPasses::SetResolvedState).
   */
  void SetDirect(bool direct, const int viewportOrigin[2], bool allTiles = false)
  {
    this->Direct = direct;
    this->AllTilesDirect = direct && allTiles;
    this->ViewportOrigin[0] = viewportOrigin[0];
    this->ViewportOrigin[1] = viewportOrigin[1];
  }

  /**
   * Composite every drawn tile's rays with `compositor` on the CPU and write the colours into
   * the resolved state (the passes' SetResolvedState must be on), instead of slab passes;
   * nullptr (the default): slab passes. Not owned; set for each run.
   */
  void SetCPUCompositor(vtkHybridCPUCompositor* compositor) { this->CPUCompositor = compositor; }

  /// The tiles of the last run (row-major over the rectangle).
  std::vector<vtkHybridRayTile>& GetTiles() { return this->Tiles; }
  /// Per tile of the last run: its slot in the passes (-1: not drawn).
  const std::vector<int>& GetSlots() const { return this->Slots; }
  const std::string& GetError() const { return this->Error; }

protected:
  vtkHybridTileScheduler();
  ~vtkHybridTileScheduler() override;

  std::vector<vtkHybridRayTile> Tiles; // kept between frames: their buffers keep their capacity
  std::vector<int> Slots;
  std::vector<float> Colors; // a CPU-composited tile's colours
  vtkHybridCPUCompositor* CPUCompositor = nullptr;
  std::string Error;
  bool Direct = false;
  bool AllTilesDirect = false;
  int ViewportOrigin[2] = { 0, 0 };

private:
  vtkHybridTileScheduler(const vtkHybridTileScheduler&) = delete;
  void operator=(const vtkHybridTileScheduler&) = delete;
};

#endif
