/**
 * @class   vtkHybridRayGridGovernor
 * @brief   Chooses each frame's image sample distance (a ray every d pixels) so that the frame
 *          fits the render time VTK allots to the volume.
 *
 * What vtkGPUVolumeRayCastMapper's AutoAdjustSampleDistances promises ("the ImageSampleDistance
 * will be varied to achieve the allocated render time of this prop"), for the hybrid mapper
 * (vtkHybridVolumeRayCastMapper::AutoAdjustImageSampleDistances). While a user turns the
 * volume, VTK's interactor styles raise the render window's DesiredUpdateRate (15 frames a
 * second by default) and the renderer allots its props 1 / rate seconds; when the interaction
 * ends the rate drops to the StillUpdateRate and the allotted time becomes long.
 *
 * The distances form a ladder: the minimum, then 1.5, 2, 3, 4, 6, 8, 12, 16, 24 and 32 pixels
 * between the minimum and the maximum, then the maximum. Every frame's real cost arrives a frame
 * or two late (Report, from vtkHybridFrameTimer) and is kept for the rung the frame used. A
 * rung's cost is estimated from its own measurement when one is recent (within RecentFrames
 * frames), else from the newest measurement of any rung scaled by the ratio of ray counts
 * (1 / d^2): whole-frame costs scaled so overstate the cost of a finer rung and understate a
 * coarser one, and the next measurement corrects either. Choose() returns
 *
 * - the minimum when a second or more is allotted (a still render: VTK's mappers treat that
 *   as a final frame, and so the finest grid, whatever it costs);
 * - else the finest rung whose estimate fits the allotted time, where a rung finer than the
 *   current one must fit in FinerMargin of it (0.8: a frame that just fits does not flip
 *   between two rungs), and the coarsest rung when none fits;
 * - the current rung while nothing has been measured yet.
 *
 * Pure CPU logic, no OpenGL: tested on synthetic costs (TestHybridRayGridGovernor).
 */
#ifndef vtkHybridRayGridGovernor_h
#define vtkHybridRayGridGovernor_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkObject.h"

#include <deque>   // for std::deque
#include <utility> // for std::pair
#include <vector>  // for std::vector

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridRayGridGovernor : public vtkObject
{
public:
  static vtkHybridRayGridGovernor* New();
  vtkTypeMacro(vtkHybridRayGridGovernor, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * The image sample distance of frame `frame`, which VTK allots `allocatedSeconds`
   * (vtkProp::GetAllocatedRenderTime) to. Frame ids increase.
   */
  double Choose(long long frame, double allocatedSeconds);

  /// Frame `frame` really cost `milliseconds` (ignored for frames this object did not choose).
  void Report(long long frame, double milliseconds);

  /// Frame `frame`'s cost is no measure of its rung (it also compiled shaders or copied data).
  void Discard(long long frame);

  /// Forget every measurement (a new scene: the costs learned no longer apply).
  void Reset();

  ///@{
  /// The finest and the coarsest distance, in [1, 32]; defaults 1 and 10 (as
  /// vtkGPUVolumeRayCastMapper's MinimumImageSampleDistance and MaximumImageSampleDistance).
  void SetDistanceRange(double minimum, double maximum);
  double GetMinimumDistance() const { return this->Ladder.front(); }
  double GetMaximumDistance() const { return this->Ladder.back(); }
  ///@}

  /// The ladder's rungs, finest first.
  const std::vector<double>& GetLadder() const { return this->Ladder; }

  /// The distance of the last Choose.
  double GetDistance() const { return this->Ladder[this->Current]; }

  /// The cost estimate of a rung's frame in milliseconds (-1 when nothing is measured).
  double Estimate(int rung, long long frame) const;

  ///@{
  /// How many frames a rung's own measurement stays the estimate of its cost. Default 30.
  vtkSetClampMacro(RecentFrames, int, 1, 100000);
  vtkGetMacro(RecentFrames, int);
  ///@}

  ///@{
  /// The part of the allotted time a finer rung's estimate must fit in. Default 0.8.
  vtkSetClampMacro(FinerMargin, double, 0.1, 1.0);
  vtkGetMacro(FinerMargin, double);
  ///@}

protected:
  vtkHybridRayGridGovernor();
  ~vtkHybridRayGridGovernor() override;

  struct Measured
  {
    double Milliseconds = -1.0;
    long long Frame = -1;
  };

  std::vector<double> Ladder;
  std::vector<Measured> Costs;                     // per rung
  std::deque<std::pair<long long, int>> Pending;   // frame -> rung, until reported
  int Current = 0;
  int Newest = -1; // the rung of the newest measurement
  int RecentFrames = 30;
  double FinerMargin = 0.8;

private:
  vtkHybridRayGridGovernor(const vtkHybridRayGridGovernor&) = delete;
  void operator=(const vtkHybridRayGridGovernor&) = delete;
};

#endif
