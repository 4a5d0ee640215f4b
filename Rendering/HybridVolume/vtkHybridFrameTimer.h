/**
 * @class   vtkHybridFrameTimer
 * @brief   What a frame of the mapper really costs: from the moment the mapper starts it to the
 *          moment the GPU has finished its last command, read back without waiting.
 *
 * Begin() reads the GL clock (glGetInteger64v(GL_TIMESTAMP): "now", without a round trip
 * through the command stream) and End() queues a timestamp query after the frame's last
 * command. Poll() collects the frames whose query has completed (GL_QUERY_RESULT_AVAILABLE, so
 * it never stalls): end - begin is the frame's latency on one clock, CPU work, waits and GPU
 * work together, which CPU wall clocks miss (the GPU finishes after the mapper returns) and
 * GPU timers of single passes miss (the CPU work between them). A ring of query objects keeps
 * a few frames in flight. Without timer queries (GL_ARB_timer_query) IsSupported() is false and
 * Poll() returns nothing.
 *
 * Owns GL query objects: ReleaseGraphicsResources(), with the context current, deletes them.
 */
#ifndef vtkHybridFrameTimer_h
#define vtkHybridFrameTimer_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkObject.h"

#include <cstdint> // for int64_t
#include <vector>  // for std::vector

class vtkOpenGLRenderWindow;

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridFrameTimer : public vtkObject
{
public:
  static vtkHybridFrameTimer* New();
  vtkTypeMacro(vtkHybridFrameTimer, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Timer queries exist in this context (call with it current).
  bool IsSupported(vtkOpenGLRenderWindow* win);

  /// The frame `id` starts now.
  void Begin(vtkOpenGLRenderWindow* win, long long id);
  /// The frame's last command has been issued.
  void End(vtkOpenGLRenderWindow* win);

  struct Measurement
  {
    long long Frame = -1;
    double Milliseconds = 0.0;
  };
  /// Frames measured since the last call, oldest first (never waits for the GPU).
  std::vector<Measurement> Poll(vtkOpenGLRenderWindow* win);

  void ReleaseGraphicsResources(vtkOpenGLRenderWindow* win);
  /// The context is gone: forget the queries without GL calls.
  void AbandonGraphicsResources();

protected:
  vtkHybridFrameTimer();
  ~vtkHybridFrameTimer() override;

  struct Slot
  {
    unsigned int Query = 0;
    long long Frame = -1;
    int64_t Begin = 0;
    bool Pending = false;
  };
  std::vector<Slot> Slots;
  size_t Next = 0;
  int Supported = -1; // -1: not probed yet
  int64_t BeginTime = 0;
  long long BeginFrame = -1;

private:
  vtkHybridFrameTimer(const vtkHybridFrameTimer&) = delete;
  void operator=(const vtkHybridFrameTimer&) = delete;
};

#endif
